"""Evaluation of the stability study: every (x, y) point of every [[map]] run, classified stable or
failed with its cause and time (reports/sluice_vv/stability.py), drawn as a map with markers by
outcome; case.toml judges the nominal runs, the failures at the largest factor and their detection."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sluice_vv.cases import CaseError, require_keys  # noqa: E402
from sluice_vv.expect import Noted  # noqa: E402
from sluice_vv.plots import stability_map  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.stability import CRASH, classify  # noqa: E402
from sluice_vv.sweep import overrides, tier_values, validate_axis  # noqa: E402

TABLES = {"map"}
MAP_KEYS = {"name", "scene", "fixed", "energy_margin", "nominal", "x", "y"}


def plan(case, m: dict, i: int, tier: str):
    path = case.folder / "case.toml"
    where = f"{path} [[map]] {i}"
    require_keys(m, MAP_KEYS, where, required={"name", "scene", "nominal", "x", "y"})
    scene = case.folder / m["scene"]
    if scene not in case.scenes:
        raise CaseError(f"{where}: scene '{m['scene']}' is not among [case] scenes")
    validate_axis(m["x"], f"{where} x")
    validate_axis(m["y"], f"{where} y")
    points = [(x, y) for x in tier_values(m["x"]["values"], tier) for y in tier_values(m["y"]["values"], tier)]
    requests = [RunRequest("run", scene, tuple(m.get("fixed", [])) + tuple(overrides(m["x"], x) + overrides(m["y"], y)))
                for x, y in points]
    return points, requests


def draw(ctx, m: dict, i: int, points, outcomes) -> Figure:
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    stability_map(ax, [p[0] for p in points], [p[1] for p in points], [o.cause for o in outcomes],
                  m["x"]["name"], m["y"]["name"])
    ax.plot([m["nominal"]["x"]], [m["nominal"]["y"]], "k+", ms=16, label="nominal")
    ax.legend(fontsize=8)
    ax.set_title(m["name"], fontsize=10)
    fig.tight_layout()
    path = ctx.figure_dir / f"stability_map_{i}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Figure(f"stability map: {m['name']} (markers by outcome)", path)


def evaluate(case, ctx) -> CaseResult:
    figures, tables, all_runs, n_undetected, measured = [], [], [], 0, {"nominal run stable": {}}
    for i, m in enumerate(case.data["map"]):
        points, requests = plan(case, m, i, ctx.tier)
        runs = ctx.runner.run_all(requests)
        all_runs += runs
        margin = float(m.get("energy_margin", 2.0))
        outcomes = [classify(r, margin) for r in runs]
        n_undetected += sum(o.cause == CRASH or (not o.stable and math.isnan(o.time)) for o in outcomes)
        figures.append(draw(ctx, m, i, points, outcomes))
        rows = [[x, y, "stable" if o.stable else "failed", "" if o.stable else o.cause, None if o.stable else o.time,
                 int(r.summary.get("n_steps", 0))] + cost_cells(r)
                for (x, y), o, r in zip(points, outcomes, runs)]
        tables.append(Table(f"{m['name']}: runs", [m["x"]["name"], m["y"]["name"], "outcome", "cause",
                                                  "failure time", "steps"] + COST_COLUMNS, rows))
        nominal = [o for (x, y), o in zip(points, outcomes) if (x, y) == (m["nominal"]["x"], m["nominal"]["y"])]
        if not nominal:
            note = "the nominal point is not in this tier's sweep"
        else:
            note = "stable" if nominal[0].stable else f"{nominal[0].cause} at t = {nominal[0].time:.4g}"
        measured["nominal run stable"][m["name"]] = Noted(float(nominal[0].stable) if nominal else None, note)
        y0, y_max = m["nominal"]["y"], max(p[1] for p in points)
        failed_at_y0 = [(x, o) for (x, y), o in zip(points, outcomes) if y == y0 and not o.stable]
        note = "; ".join(f"{m['x']['name']} = {x:g}: {o.cause} at t = {o.time:.4g}" for x, o in failed_at_y0)
        measured.setdefault(f"runs failed at the nominal {m['y']['name']} ({y0:g})", {})[m["name"]] = \
            Noted(float(len(failed_at_y0)), note or "none")
        measured.setdefault(f"failures at the largest {m['y']['name']} ({y_max:g})", {})[m["name"]] = \
            float(sum(not o.stable for p, o in zip(points, outcomes) if p[1] == y_max))
    measured["failures without a detected cause and time"] = float(n_undetected)
    return CaseResult(case.name, case.kind, case.claim, [], figures, tables, total_cost(all_runs), measured=measured)
