"""Runs cases: one folder at a time, a broken or crashing case becoming a failed result, never
an exception that stops the suite and never a pass."""

from __future__ import annotations

import traceback
from pathlib import Path
from typing import Callable

from .cases import Case, CaseError, load_case
from .checks import failed
from .context import Context
from .report import CaseResult


def run_case(folder: Path, ctx_for: Callable[[Case], Context]) -> CaseResult:
    name = folder.name
    try:
        case = load_case(folder)
    except (CaseError, OSError, SyntaxError) as e:
        return CaseResult(name, "broken", "", [failed(name, "collect", str(e))], [], [], {})
    try:
        result = case.evaluator.evaluate(case, ctx_for(case))
    except Exception as e:  # noqa: BLE001 - any crash is a failed case
        detail = "".join(traceback.format_exception_only(type(e), e)).strip()
        return CaseResult(case.name, case.kind, case.claim, [failed(case.name, "evaluate", detail)], [], [], {})
    if not isinstance(result, CaseResult) or not result.checks:
        return CaseResult(case.name, case.kind, case.claim,
                          [failed(case.name, "evaluate", "the case produced no check")], [], [], {})
    return result
