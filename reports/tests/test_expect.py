"""The [[expect]] tables: a check that passes, one that fails, an expected failure and its alarm when
it passes, orders on the finest pair, and tables that name what was not measured."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from sluice_vv.context import Context
from sluice_vv.expect import ExpectError, Ladder, Noted, judge, validate
from sluice_vv.report import all_warnings
from sluice_vv.suite import run_case


def table(**keys) -> dict:
    return {"kind": "derived", "reason": "theory", **keys}


def one(e: dict, measured: dict):
    checks = judge("c", validate([e], "case.toml"), measured)
    assert len(checks) == 1, [c.name for c in checks]
    return checks[0]


def test_a_bound_passes_and_fails_with_its_kind_and_reason() -> None:
    e = table(quantity="slope error", op="<=", bound=0.03, kind="acceptance", reason="1 % of u_max")
    check = one(e, {"slope error": 0.02})
    assert (check.name, check.status, check.measured, check.expected) == ("slope error", "PASS", 0.02, "<= 0.03")
    assert check.detail == "acceptance: 1 % of u_max"
    assert one(e, {"slope error": 0.031}).status == "FAIL"
    assert one(e, {"slope error": math.nan}).status == "FAIL"
    assert one(table(quantity="x", op="within", bound=[1.0, 2.0], unit="m"), {"x": 2.5}).expected == "in [1, 2] m"
    noted = one(e, {"slope error": Noted(0.05, "2 runs failed")})
    assert noted.status == "FAIL" and noted.detail == "2 runs failed; acceptance: 1 % of u_max"
    missing = one(e, {"slope error": Noted(None, "not in this tier's sweep")})
    assert missing.status == "FAIL" and "NaN" in missing.detail and "not in this tier's sweep" in missing.detail


def test_an_expected_failure_is_xfail_and_alarms_when_it_passes() -> None:
    e = table(quantity="front lead", op="<=", bound=0.25, expected_failure="issue 10: the gate")
    failing = one(e, {"front lead": 0.36})
    assert failing.status == "XFAIL" and failing.expected_failure == "issue 10: the gate"
    passing = one(e, {"front lead": 0.2})
    assert passing.status == "XPASS"
    from sluice_vv.report import CaseResult
    warnings = all_warnings([CaseResult("c", "validation", "", [failing, passing])])
    assert len(warnings) == 1 and "take it off the list" in warnings[0].text and warnings[0].check == "front lead"


def test_labels_levels_and_a_bound_per_level() -> None:
    measured = {"discharge error": {"Re = 10": Ladder([0.1, 0.05], [0.02, 0.02]),
                                    "Re = 100": Ladder([0.1, 0.05], [0.02, 0.01])},
                "dr / H": {"Re = 10": Ladder([0.1, 0.05], [0.1, 0.05]), "Re = 100": Ladder([0.1, 0.05], [0.1, 0.05])}}
    e = table(quantity="discharge error", at="Re = *", level="every", op="<=", bound=0.3, bound_per="dr / H")
    checks = judge("c", validate([e], "case.toml"), measured)
    assert [(c.name, c.status, c.expected) for c in checks] == [
        ("Re = 10, dr = 0.1: discharge error", "PASS", "<= 0.03"),
        ("Re = 10, dr = 0.05: discharge error", "FAIL", "<= 0.015"),
        ("Re = 100, dr = 0.1: discharge error", "PASS", "<= 0.03"),
        ("Re = 100, dr = 0.05: discharge error", "PASS", "<= 0.015")]
    finest = one(table(quantity="discharge error", at="Re = 100", level="finest", op="<=", bound=0.01,
                       name="{at}, dr = {dr}: finest"), measured)
    assert (finest.name, finest.measured) == ("Re = 100, dr = 0.05: finest", 0.01)
    unscaled = judge("c", validate([dict(e, at="Re = 10", bound_per="dr")], "case.toml"), {**measured, "dr": {"Re = 100": 0.1}})
    assert all(c.status == "FAIL" and "bound_per 'dr' has no number" in c.detail for c in unscaled)
    worst = one(table(quantity="discharge error", at="Re = 100", level="max", op="<=", bound=0.01), measured)
    assert (worst.measured, worst.status) == (0.02, "FAIL")


def test_order_is_judged_on_the_finest_pair_one_sided_with_the_fit_as_information() -> None:
    # Orders 2 then 0.5: the fit over three levels is 1.25, the finest pair 0.5.
    ladder = Ladder([0.1, 0.05, 0.025], [1.0, 0.25, 0.25 / math.sqrt(2)])
    e = table(quantity="error", order=1.0, tolerance=0.2)
    check = one(e, {"error": ladder})
    assert check.name == "error: order" and check.status == "FAIL"
    assert check.measured == pytest.approx(0.5) and check.expected == ">= 0.8"
    assert "fitted 1.25 over 3 levels" in check.detail
    assert one(dict(e, order_from="fit"), {"error": ladder}).status == "PASS"
    superconvergent = one(e, {"error": Ladder([0.1, 0.05], [1.0, 1.0 / 8])})
    assert superconvergent.status == "PASS" and "superconvergent" in superconvergent.detail
    assert one(e, {"error": Ladder([0.1, 0.05], [1.0, 0.0])}).status == "FAIL"  # an error of exactly zero
    assert one(e, {"error": 0.1}).status == "FAIL"  # one number has no order
    three = dict(e, min_levels=3)
    assert judge("c", validate([three], "case.toml"), {"error": Ladder([0.1, 0.05], [1.0, 0.5])}) == []
    assert one(three, {"error": ladder}).status == "FAIL"


@pytest.mark.parametrize("measured, message", [
    ({}, "measured no 'error'"),
    ({"error": {"Re = 10": 0.1}}, "say which with at"),
])
def test_what_was_not_measured_fails(measured: dict, message: str) -> None:
    check = one(table(quantity="error", op="<=", bound=1.0), measured)
    assert check.status == "FAIL" and message in check.detail


def test_a_label_that_matches_nothing_fails_and_is_never_an_expected_failure() -> None:
    e = table(quantity="error", at=["Re = 10", "Re = 1000"], op="<=", bound=1.0, expected_failure="issue 1")
    checks = judge("c", validate([e], "case.toml"), {"error": {"Re = 10": 0.5}})
    assert [c.status for c in checks] == ["FAIL"] and "'Re = 1000' matches no label" in checks[0].detail


def test_two_checks_with_one_name_fail() -> None:
    e = table(quantity="error", op="<=", bound=1.0)
    checks = judge("c", validate([e, e], "case.toml"), {"error": 0.5})
    assert checks[-1].status == "FAIL" and "two checks are named 'error'" in checks[-1].detail


@pytest.mark.parametrize("e, message", [
    ({"quantity": "x", "op": "<=", "bound": 1.0, "reason": "r"}, "'kind' is missing"),
    (table(quantity="x", op="<=", bound=1.0, kind="hunch"), "must be one of"),
    (table(quantity="x", op="<=", bound=1.0, reason=""), "'reason' is missing"),
    (table(quantity="x", op="<", bound=1.0), "operator '<'"),
    (table(quantity="x", op="within", bound=[2.0, 1.0]), "empty"),
    (table(quantity="x", op="<=", bound=1.0, colour=1), "unknown key 'colour'"),
    (table(quantity="x", order=1.0), "'tolerance' is missing"),
    (table(quantity="x", order=1.0, tolerance=0.1, op=">="), "one-sided"),
    (table(quantity="x", op="<=", bound=1.0, tolerance=0.1), "belongs to an order check"),
    (table(quantity="x", op="<=", bound=1.0, level="last"), "level = 'last'"),
    (table(quantity="x", op="<=", bound=1.0, expected_failure=""), "needs a reason"),
    (table(quantity="x", order=1.0, tolerance=0.1, min_levels=1), "min_levels"),
])
def test_a_table_that_cannot_be_judged_is_refused(e: dict, message: str) -> None:
    with pytest.raises(ExpectError, match=message):
        validate([e], "case.toml")


CASE = '[case]\nname = "ladder"\nkind = "verification"\nclaim = "x"\nscenes = ["scene.toml"]\n'
EVALUATOR = """
from sluice_vv.expect import Ladder
from sluice_vv.report import CaseResult
TABLES = set()
def evaluate(case, ctx):
    return CaseResult(case.name, case.kind, case.claim, [], measured={"error": Ladder([0.1, 0.05], [0.2, 0.1])})
"""


def write_case(root: Path, expect: str) -> Path:
    folder = root / "verification" / "ladder"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "scene.toml").write_text("[numerics]\ndr = 0.1\n")
    (folder / "case.toml").write_text(CASE + expect)
    (folder / "evaluate.py").write_text(EVALUATOR)
    return folder


def test_the_suite_judges_the_tables_of_a_case(tmp_path: Path) -> None:
    ctx = lambda case: Context("quick", None, tmp_path)  # noqa: E731 - the evaluator runs nothing
    order = '[[expect]]\nquantity = "error"\norder = 1.0\ntolerance = 0.1\nkind = "derived"\nreason = "r"\n'
    bound = '[[expect]]\nquantity = "error"\nlevel = "finest"\nop = "<="\nbound = 0.05\nkind = "acceptance"\nreason = "r"\n'
    folder = write_case(tmp_path, order + bound + '[expected_failures]\n"error" = "issue 3"\n')
    result = run_case(folder, ctx)
    assert [(c.name, c.status) for c in result.checks] == [("error: order", "PASS"), ("error", "XFAIL")]
    (folder / "case.toml").write_text(CASE + order.replace("kind = \"derived\"\n", ""))
    broken = run_case(folder, ctx)
    assert broken.kind == "broken" and "'kind' is missing" in broken.checks[0].detail
    (folder / "evaluate.py").write_text(EVALUATOR.replace("TABLES = set()", 'TABLES = {"expect"}'))
    claimed = run_case(folder, ctx)
    assert claimed.kind == "broken" and "the harness's" in claimed.checks[0].detail
