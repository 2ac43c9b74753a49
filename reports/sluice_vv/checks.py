"""Pass/fail verdicts for verification and validation cases.

Each check compares one measured number with a one-sided bound. One-sided on
purpose: a scheme that converges faster than promised, or an error smaller than
tolerated, must pass. A missing or NaN measurement always fails, so a crashed
run can never turn into a green report.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Check:
    """One verdict: `expected` is human-readable, e.g. ">= 1.8" or "<= 0.05"."""

    case: str
    name: str
    measured: float
    expected: str
    passed: bool
    detail: str = ""


def _as_float(measured: float | None) -> float:
    return math.nan if measured is None else float(measured)


def _missing_detail(measured: float | None, detail: str) -> str:
    reason = "measured value is missing (None)" if measured is None else "measured value is NaN"
    return f"{reason}; {detail}" if detail else reason


def _bounded(
    case: str, name: str, measured: float | None, bound: float, op: str, detail: str
) -> Check:
    value = _as_float(measured)
    expected = f"{op} {float(bound):g}"
    if math.isnan(value):
        return Check(case, name, value, expected, False, _missing_detail(measured, detail))
    passed = value >= bound if op == ">=" else value <= bound
    return Check(case, name, value, expected, bool(passed), detail)


def at_least(
    case: str, name: str, measured: float | None, bound: float, detail: str = ""
) -> Check:
    """Pass when measured >= bound (e.g. an observed convergence order)."""
    return _bounded(case, name, measured, bound, ">=", detail)


def at_most(
    case: str, name: str, measured: float | None, bound: float, detail: str = ""
) -> Check:
    """Pass when measured <= bound (e.g. a relative error)."""
    return _bounded(case, name, measured, bound, "<=", detail)


def failed(case: str, name: str, reason: str) -> Check:
    """A failing check for a case that could not produce a measurement at all."""
    return Check(case, name, math.nan, "run completes", False, reason)
