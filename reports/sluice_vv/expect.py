"""A case's checks as data: the [[expect]] tables of case.toml, judged against what evaluate.py measured.

evaluate.py only measures: it returns CaseResult.measured, a dict from a quantity's name to a number,
a Ladder (one number per resolution level), or a dict from a label (e.g. "Re = 10") to either; a
number may come as Noted(value, note), the note (e.g. which runs failed) heading the check's detail. Each
[[expect]] names one quantity and how it is judged:

    quantity = "profile error"   the key in measured (required)
    at = ["Re = 10*"]            labelled quantities: which labels (fnmatch patterns; each match is
                                 one check); required for a labelled quantity, refused otherwise
    level = "finest"             a Ladder judged by a bound: "finest", "every" (one check per level)
                                 or "max" (the largest over the levels)
    op = "<=", bound = 0.01      a bound: "<=", ">=" or "within" with bound = [low, high]
    bound_per = "dr / H"         the bound is multiplied by this measured quantity (same label, level)
    order = 1.0, tolerance = 0.2 a Ladder's order of convergence instead of a bound, one-sided:
                                 observed >= order - tolerance. order_from = "finest pair" (default:
                                 the local order between the two finest levels) or "fit" (least
                                 squares over the finest fit_levels levels, default all); the detail
                                 gives the other as information
    min_levels = 3               a Ladder with fewer levels (a lower tier runs fewer) is not judged
                                 by this table: the tier's levels, like the table, are data
    unit, kind, reason           kind is "derived" (from theory), "acceptance" (from the paper or a
                                 user need) or "guard"; kind and reason are required
    name = "{at}: profile"       the check's name ({at}, {dr}: the level's, {quantity}); default "{quantity}",
                                 "{at}: {quantity}", with ", dr = {dr}" for level = "every"
    expected_failure = "issue 7" a known failure, reported XFAIL (XPASS, with its warning, when it passes)

A quantity, label or level that is not there is a failed check, never a skipped one.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from fnmatch import fnmatchcase
from typing import Any, Sequence

from .checks import Check, Expectation, failed
from .convergence import ConvergenceError, fit_order, local_orders

KEYS = {"quantity", "at", "level", "min_levels", "op", "bound", "bound_per", "order", "tolerance", "order_from", "fit_levels",
        "unit", "kind", "reason", "name", "expected_failure"}
BAND_KINDS = ("derived", "acceptance", "guard")
LEVELS = ("finest", "every", "max")
ORDER_FROM = ("finest pair", "fit")


class ExpectError(ValueError):
    """An [[expect]] table that cannot be judged; the message names its index and key."""


@dataclass(frozen=True)
class Ladder:
    """One measured number per resolution level, any order of dr (sorted coarse to fine here)."""

    dr: tuple[float, ...]
    values: tuple[float, ...]

    def __init__(self, dr: Sequence[float], values: Sequence[float]) -> None:
        if len(dr) != len(values):
            raise ValueError(f"Ladder: {len(dr)} dr against {len(values)} values")
        pairs = sorted(zip((float(d) for d in dr), (float(v) for v in values)), key=lambda p: -p[0])
        object.__setattr__(self, "dr", tuple(p[0] for p in pairs))
        object.__setattr__(self, "values", tuple(p[1] for p in pairs))


@dataclass(frozen=True)
class Noted:
    """A measured number with what the reader should see beside it (None: not measured)."""

    value: float | None
    note: str


def validate(tables: Any, where: str) -> list[dict]:
    """The [[expect]] array, checked for its keys; raises ExpectError naming the table and the key."""
    if not isinstance(tables, list):
        raise ExpectError(f"{where}: expect must be an array of tables ([[expect]])")
    for i, e in enumerate(tables):
        at = f"{where} [[expect]] {i}"
        unknown = sorted(set(e) - KEYS)
        if unknown:
            raise ExpectError(f"{at}: unknown key '{unknown[0]}' (known: {', '.join(sorted(KEYS))})")
        for key in ("quantity", "kind", "reason"):
            if not (isinstance(e.get(key), str) and e[key].strip()):
                raise ExpectError(f"{at}: '{key}' is missing (a non-empty string)")
        if e["kind"] not in BAND_KINDS:
            raise ExpectError(f"{at}: kind = '{e['kind']}' must be one of {BAND_KINDS}")
        is_order = "order" in e
        if is_order:
            if "op" in e or "bound" in e or "level" in e or "bound_per" in e:
                raise ExpectError(f"{at}: an order check is one-sided (order, tolerance): no op, bound or level")
            if "tolerance" not in e:
                raise ExpectError(f"{at}: 'tolerance' is missing (observed >= order - tolerance)")
            if e.get("order_from", "finest pair") not in ORDER_FROM:
                raise ExpectError(f"{at}: order_from = '{e['order_from']}' must be one of {ORDER_FROM}")
        else:
            if "op" not in e or "bound" not in e:
                raise ExpectError(f"{at}: needs op and bound, or order and tolerance")
            for key in ("tolerance", "order_from", "fit_levels"):
                if key in e:
                    raise ExpectError(f"{at}: '{key}' belongs to an order check (order = ...)")
            try:
                Expectation(e["op"], e["bound"])
            except (TypeError, ValueError) as err:
                raise ExpectError(f"{at}: {err}") from err
            if "level" in e and e["level"] not in LEVELS:
                raise ExpectError(f"{at}: level = '{e['level']}' must be one of {LEVELS}")
        if "min_levels" in e and not (isinstance(e["min_levels"], int) and e["min_levels"] >= 2):
            raise ExpectError(f"{at}: min_levels must be an integer >= 2")
        if "expected_failure" in e and not (isinstance(e["expected_failure"], str) and e["expected_failure"].strip()):
            raise ExpectError(f"{at}: expected_failure needs a reason (a non-empty string)")
    return tables


def _labelled(e: dict, value: Any, case: str, where: str) -> list[tuple[str | None, Any]] | Check:
    """(label, value) pairs the table judges, or a failed check."""
    if not isinstance(value, dict):
        if "at" in e:
            return failed(case, where, f"'{e['quantity']}' has no labels, but the table names at = {e['at']}")
        return [(None, value)]
    if "at" not in e:
        return failed(case, where, f"'{e['quantity']}' is labelled ({', '.join(value)}): say which with at")
    patterns = [e["at"]] if isinstance(e["at"], str) else list(e["at"])
    picked = [(label, v) for label, v in value.items() if any(fnmatchcase(label, p) for p in patterns)]
    unmatched = [p for p in patterns if not any(fnmatchcase(label, p) for label in value)]
    if unmatched:
        return failed(case, where, f"at = '{unmatched[0]}' matches no label of '{e['quantity']}' ({', '.join(value)})")
    return picked


def _name(e: dict, label: str | None, dr: float | None, is_order: bool) -> str:
    if "name" in e:
        return e["name"].format(at=label, dr=dr, quantity=e["quantity"])
    head = e["quantity"] + (": order" if is_order else "")
    prefix = ", ".join(p for p in (label, f"dr = {dr:g}" if e.get("level") == "every" else None) if p)
    return f"{prefix}: {head}" if prefix else head


def _order_check(case: str, e: dict, name: str, ladder: Any, detail: str) -> Check:
    if not isinstance(ladder, Ladder):
        return failed(case, name, f"'{e['quantity']}' is no Ladder: an order needs one value per level")
    try:
        local = local_orders(ladder.dr, ladder.values)
        fit = fit_order(ladder.dr, ladder.values, n_finest=min(e.get("fit_levels", len(ladder.dr)), len(ladder.dr)))
    except ConvergenceError as err:
        return failed(case, name, str(err))
    expected = float(e["order"])
    from_fit = e.get("order_from", "finest pair") == "fit"
    observed = fit.order if from_fit else local[-1]
    info = (f"expected order {expected:g} - {float(e['tolerance']):g}; "
            f"{'judged' if not from_fit else 'shown'}: local orders {', '.join(f'{p:.2f}' for p in local)} "
            f"(coarse to fine); {'judged' if from_fit else 'shown'}: fitted {fit.order:.2f} over {fit.n_levels} levels")
    if observed > expected + 0.5:
        info += f"; superconvergent by {observed - expected:.2f}"
    expectation = Expectation(">=", expected - float(e["tolerance"]), e.get("unit"))
    return Check(case, name, observed, expectation.text(), bool(expectation.holds(observed)),
                 f"{info}. {detail}", expectation)


def _bound_check(case: str, e: dict, name: str, value: Any, scale: Any, detail: str) -> Check:
    bound = e["bound"]
    if "bound_per" in e:
        if not isinstance(scale, (int, float)) or isinstance(scale, bool):
            return failed(case, name, f"bound_per '{e['bound_per']}' has no number for this check")
        bound = [b * scale for b in bound] if isinstance(bound, list) else bound * scale
    if isinstance(value, Noted):
        detail = f"{value.note}; {detail}"
        value = math.nan if value.value is None else value.value
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return failed(case, name, f"'{e['quantity']}' is not a number here ({type(value).__name__}): "
                                  "a Ladder needs level = finest, every or max")
    expectation = Expectation(e["op"], bound, e.get("unit"))
    measured = float(value)
    if math.isnan(measured):
        return Check(case, name, measured, expectation.text(), False, f"measured value is NaN; {detail}", expectation)
    return Check(case, name, measured, expectation.text(), bool(expectation.holds(measured)), detail, expectation)


def _levels(e: dict, value: Any) -> list[tuple[float | None, Any]]:
    """(dr, value) pairs a bound judges: a Ladder by its level, anything else as it is."""
    if not isinstance(value, Ladder) or "level" not in e:
        return [(None, value)]
    if e["level"] == "finest":
        return [(value.dr[-1], value.values[-1])]
    if e["level"] == "max":
        return [(None, math.nan if any(math.isnan(v) for v in value.values) else max(value.values))]
    return list(zip(value.dr, value.values))


def _scale_at(scale: Any, label: str | None, dr: float | None, level: str | None) -> Any:
    if isinstance(scale, dict):
        scale = scale.get(label)
    if isinstance(scale, Ladder):
        return dict(zip(scale.dr, scale.values)).get(dr) if level in ("every", "finest") else None
    return scale


def judge(case: str, tables: Sequence[dict], measured: dict[str, Any]) -> list[Check]:
    """One or more checks per [[expect]] table; a missing quantity, label or duplicate name fails."""
    checks: list[Check] = []
    for i, e in enumerate(tables):
        where = f"[[expect]] {i} ({e['quantity']})"
        if e["quantity"] not in measured:
            checks.append(failed(case, where, f"the case measured no '{e['quantity']}' "
                                              f"(measured: {', '.join(measured) or 'nothing'})"))
            continue
        if "bound_per" in e and e["bound_per"] not in measured:
            checks.append(failed(case, where, f"bound_per: the case measured no '{e['bound_per']}'"))
            continue
        picked = _labelled(e, measured[e["quantity"]], case, where)
        if isinstance(picked, Check):
            checks.append(picked)
            continue
        detail = f"{e['kind']}: {e['reason'].strip()}"
        made = []
        for label, value in picked:
            if isinstance(value, Ladder) and len(value.dr) < e.get("min_levels", 0):
                continue
            if "order" in e:
                made.append(_order_check(case, e, _name(e, label, None, True), value, detail))
                continue
            for dr, v in _levels(e, value):
                scale = _scale_at(measured[e["bound_per"]], label, dr, e.get("level")) if "bound_per" in e else None
                made.append(_bound_check(case, e, _name(e, label, dr, False), v, scale, detail))
        if "expected_failure" in e:
            made = [dataclasses.replace(c, expected_failure=e["expected_failure"]) for c in made]
        checks += made
    seen: set[str] = set()
    for c in checks:
        if c.name in seen:
            checks.append(failed(case, "expect", f"two checks are named '{c.name}': give the tables a name"))
            break
        seen.add(c.name)
    return checks
