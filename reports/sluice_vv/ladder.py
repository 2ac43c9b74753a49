"""A case's resolution ladder: the levels its tier runs, their runs, and the CaseResult of a case that
measures Ladders on them (its levels table, its speed-accuracy samples, its cost).

A new ladder case's evaluate.py is then: run_ladder, one measurement per run, ladder_result; its
case.toml declares the checks ([[expect]], sluice_vv/expect.py)."""

from __future__ import annotations

from typing import Sequence

from .cases import require_keys
from .checks import failed
from .convergence import ConvergenceError, local_orders
from .expect import Ladder
from .report import CaseResult, Figure, Table
from .runner import COST_COLUMNS, RunRequest, cost_cells, total_cost
from .speed_accuracy import sample

LADDER_KEYS = {"dr", "h_over_dr", "levels"}


def run_ladder(case, ctx, command: str = "run"):
    """(dr, runs, failure) for the [ladder] of case.toml at ctx.tier, each level run on the case's
    first scene at its dr and h/dr; failure is a CaseResult naming the first failed run, else None."""
    ladder = case.data["ladder"]
    require_keys(ladder, LADDER_KEYS, f"{case.folder / 'case.toml'} [ladder]", required=LADDER_KEYS)
    dr = ladder["dr"][: ladder["levels"][ctx.tier]]
    runs = ctx.runner.run_all([RunRequest(command, case.scenes[0], (f"numerics.dr={d}", f"numerics.h_over_dr={ladder['h_over_dr']}"))
                               for d in dr])
    bad = [r for r in runs if not r.ok]
    failure = CaseResult(case.name, case.kind, case.claim, [failed(case.name, "runs", bad[0].cause)]) if bad else None
    return dr, runs, failure


def ladder_result(case, dr: Sequence[float], runs, measured: dict, figures: Sequence[Figure], sample_of: str) -> CaseResult:
    """The CaseResult of a case whose measured quantities are Ladders over dr: a levels table (dr,
    particles, steps, each Ladder, and beside each quantity an order check judges its local order
    from the next coarser level, then the cost), and the speed-accuracy samples of sample_of."""
    ordered = {e["quantity"] for e in case.data.get("expect", []) if "order" in e}
    columns, cells = ["dr", "particles", "steps"], [list(dr), [int(r.summary["n_particles"]) for r in runs],
                                                      [int(r.summary["n_steps"]) for r in runs]]
    for quantity, ladder in measured.items():
        if not isinstance(ladder, Ladder):
            continue
        columns.append(quantity)
        cells.append(list(ladder.values))
        if quantity in ordered:
            try:
                orders = [None] + local_orders(ladder.dr, ladder.values)
            except ConvergenceError:
                orders = [None] * len(dr)
            columns.append("local order")
            cells.append(orders)
    rows = [[c[i] for c in cells] + cost_cells(r) for i, r in enumerate(runs)]
    table = Table("levels (local order: from the next coarser level)", columns + COST_COLUMNS, rows)
    samples = [sample(r, {"dr": d}, e, sample_of) for d, r, e in zip(dr, runs, measured[sample_of].values)]
    return CaseResult(case.name, case.kind, case.claim, [], list(figures), [table], total_cost(runs), samples,
                      measured=measured)
