"""What a case's evaluator is handed: the tier, the runner, and a folder for its figures."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .runner import Runner


@dataclass(frozen=True)
class Context:
    tier: str
    runner: Runner
    figure_dir: Path
