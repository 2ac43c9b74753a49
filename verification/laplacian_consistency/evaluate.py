"""Evaluation of the Laplacian consistency case: relative errors of L, D, G+ and G- in the bulk and
in the wall layer over two resolution ladders, and their local orders; case.toml judges them.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import CaseError, require_keys  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.convergence import ConvergenceError, fit_order, local_orders  # noqa: E402
from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.speed_accuracy import sample  # noqa: E402

TABLES = {"ladder"}
OPERATORS = ("L", "D", "G+", "G-")
REGIONS = ("bulk", "wall")
LADDER_KEYS = {"name", "dr", "h_over_dr", "levels"}


def relative_errors(csv_path, h: float) -> dict[tuple[str, str], float]:
    """Relative L2 error of each operator in each region, from the solver's per-particle output."""
    d = np.genfromtxt(csv_path, delimiter=",", names=True)
    grad_exact = np.stack([d["grad_exact_x"], d["grad_exact_y"]], axis=1)
    pairs = {
        "L": (d["lap"][:, None], d["lap_exact"][:, None]),
        "D": (d["div"][:, None], d["div_exact"][:, None]),
        "G+": (np.stack([d["gplus_x"], d["gplus_y"]], axis=1), grad_exact),
        "G-": (np.stack([d["gminus_x"], d["gminus_y"]], axis=1), grad_exact),
    }
    wall = d["wall_distance"] < 2.0 * h
    out = {}
    for op, (num, exact) in pairs.items():
        for region, mask in (("bulk", ~wall), ("wall", wall)):
            err = np.sqrt(np.sum((num[mask] - exact[mask]) ** 2))
            ref = np.sqrt(np.sum(exact[mask] ** 2))
            out[(op, region)] = float(err / ref) if mask.any() else math.nan
    return out


def validate(case) -> None:
    path = case.folder / "case.toml"
    for i, ladder in enumerate(case.data.get("ladder", [])):
        require_keys(ladder, LADDER_KEYS, f"{path} [[ladder]] {i}", required=LADDER_KEYS)
        if len(ladder["dr"]) != len(ladder["h_over_dr"]):
            raise CaseError(f"{path} [[ladder]] {ladder['name']}: dr and h_over_dr differ in length")


def plot_ladder(ctx, scene: str, ladder: str, dr, errors) -> Figure:
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    for ax, region in zip(axes, REGIONS):
        for op in OPERATORS:
            e = np.array([lvl[(op, region)] for lvl in errors])
            label = op
            try:
                label += f" (order {fit_order(dr, e, n_finest=min(3, len(dr))).order:.2f})"
            except ConvergenceError:
                pass
            ax.loglog(dr, e, "o-", label=label)
        ref = errors[0][("L", region)]
        ax.loglog(dr, ref * (np.array(dr) / dr[0]) ** 1, "k--", lw=0.8, label="slope 1")
        ax.set_title(f"{region}")
        ax.set_xlabel("dr")
        ax.set_ylabel("relative L2 error")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{scene}, {ladder}")
    fig.tight_layout()
    path = ctx.figure_dir / f"{scene.removesuffix('.toml')}_{ladder}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Figure(f"{scene}: {ladder} (fitted order over the 3 finest levels)", path)


def evaluate(case, ctx) -> CaseResult:
    validate(case)
    name = case.name
    checks, figures, tables, samples, all_runs, measured = [], [], [], [], [], {}
    for scene in case.scenes:
        for ladder in case.data["ladder"]:
            n = ladder["levels"][ctx.tier]
            dr, ratio = ladder["dr"][:n], ladder["h_over_dr"][:n]
            requests = [RunRequest("operators", scene, (f"numerics.dr={d}", f"numerics.h_over_dr={r}"))
                        for d, r in zip(dr, ratio)]
            runs = ctx.runner.run_all(requests)
            tag = f"{scene.name}:{ladder['name']}"
            bad = [r for r in runs if not r.ok]
            if bad:
                checks.append(failed(name, tag, f"run failed: {bad[0].cause}"))
                continue
            errors = [relative_errors(r.folder / "particles.csv", r.summary["h"]) for r in runs]
            all_runs += runs
            samples += [sample(r, {"scene": scene.name, "ladder": ladder["name"], "dr": d, "h/dr": q},
                               e[("L", "bulk")], "L bulk rel. L2 error")
                        for r, d, q, e in zip(runs, dr, ratio, errors)]
            figures.append(plot_ladder(ctx, scene.name, ladder["name"], dr, errors))
            rows = []
            for i, (r, e) in enumerate(zip(runs, errors)):
                rows.append([r.summary["dr"], r.summary["h_over_dr"], int(r.summary["n_particles"])]
                            + [e[(op, reg)] for reg in REGIONS for op in OPERATORS]
                            + cost_cells(r))
            tables.append(Table(f"{tag}: relative L2 errors per level",
                                ["dr", "h/dr", "particles"] + [f"{op} {reg}" for reg in REGIONS for op in OPERATORS]
                                + COST_COLUMNS, rows))
            order_rows = []
            for reg in REGIONS:
                for op in OPERATORS:
                    e = [lvl[(op, reg)] for lvl in errors]
                    order_rows.append([f"{op} {reg}"] + local_orders(dr, e))
                    measured.setdefault("relative L2 error", {})[f"{tag}:{op}:{reg}"] = Ladder(dr, e)
            tables.append(Table(f"{tag}: local orders between consecutive levels",
                                ["operator region"] + [f"{dr[i]}->{dr[i + 1]}" for i in range(len(dr) - 1)],
                                order_rows))
    return CaseResult(name, case.kind, case.claim, checks, figures, tables, total_cost(all_runs), samples,
                      measured=measured)
