"""Make the `sluice_vv` package importable when pytest runs from the repository root."""

import sys
from pathlib import Path

_REPORTS_DIR = str(Path(__file__).resolve().parent.parent)
if _REPORTS_DIR not in sys.path:
    sys.path.insert(0, _REPORTS_DIR)
