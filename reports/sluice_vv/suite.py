"""Runs cases: one folder at a time, a broken or crashing case becoming a failed result, never
an exception that stops the suite and never a pass. After a case's own evaluation, the harness adds
what every case with samples gets: error against cost and the Pareto table; it judges the measured
quantities by the case's [[expect]] tables and marks the checks that its [expected_failures] names."""

from __future__ import annotations

import dataclasses
import traceback
from pathlib import Path
from typing import Callable

from . import speed_accuracy
from . import expect
from .cases import EXPECT, EXPECTED_FAILURES, Case, CaseError, load_case
from .checks import failed
from .context import Context
from .report import CaseResult


def with_speed_accuracy(case: Case, result: CaseResult, figure_dir: Path) -> CaseResult:
    """The error-vs-cost figure and the Pareto tables, from the samples the case declared."""
    if not result.samples:
        return result
    target = case.data.get("speed_accuracy", {}).get("target_error")
    figure = speed_accuracy.figure(result.samples, case.name, figure_dir / "speed_accuracy.png")
    return dataclasses.replace(result, figures=result.figures + [figure],
                               tables=result.tables + speed_accuracy.tables(result.samples, target))


def with_expectations(case: Case, result: CaseResult) -> CaseResult:
    """The checks of the case's [[expect]] tables, judged against result.measured, after the case's
    own checks (e.g. a failed run). A case whose runs failed measured nothing: its own failed check
    says why, and the tables are not judged."""
    if EXPECT not in case.data:
        return result
    if not result.measured and result.checks:
        return result
    return dataclasses.replace(result, checks=result.checks + expect.judge(case.name, case.data[EXPECT], result.measured))


def with_expected_failures(case: Case, result: CaseResult) -> CaseResult:
    """Each check named in [expected_failures] carries its reason; a name that matches no check is
    a failed check, so a renamed check cannot leave a stale entry behind unnoticed."""
    reasons = case.data.get(EXPECTED_FAILURES, {})
    if not reasons:
        return result
    checks = [dataclasses.replace(c, expected_failure=reasons[c.name]) if c.name in reasons else c
              for c in result.checks]
    names = {c.name for c in result.checks}
    checks += [failed(case.name, EXPECTED_FAILURES, f"'{n}' is listed but the case has no such check")
               for n in reasons if n not in names]
    return dataclasses.replace(result, checks=checks)


def run_case(folder: Path, ctx_for: Callable[[Case], Context]) -> CaseResult:
    name = folder.name
    try:
        case = load_case(folder)
    except (CaseError, OSError, SyntaxError) as e:
        return CaseResult(name, "broken", "", [failed(name, "collect", str(e))], [], [], {})
    try:
        ctx = ctx_for(case)
        result = case.evaluator.evaluate(case, ctx)
        if isinstance(result, CaseResult):
            result = with_expectations(case, with_speed_accuracy(case, result, ctx.figure_dir))
    except Exception as e:  # noqa: BLE001 - any crash is a failed case
        detail = "".join(traceback.format_exception_only(type(e), e)).strip()
        return CaseResult(case.name, case.kind, case.claim, [failed(case.name, "evaluate", detail)], [], [], {})
    if not isinstance(result, CaseResult) or not result.checks:
        return CaseResult(case.name, case.kind, case.claim,
                          [failed(case.name, "evaluate", "the case produced no check")], [], [], {})
    return dataclasses.replace(with_expected_failures(case, result), drift=case.data.get("drift", {}))
