"""Evaluation of the hydrostatic tank: pressure against rho g (d - z) at the end and the spurious
velocity over the run, over a resolution ladder; case.toml judges them."""

from __future__ import annotations

import csv
import dataclasses

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import CaseError, require_keys  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.expect import Ladder, Noted  # noqa: E402
from sluice_vv.ladder import ladder_result, run_ladder  # noqa: E402
from sluice_vv.plots import convergence  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import resolved  # noqa: E402

TABLES = {"ladder", "series"}
LATE = 1.0  # s: the spurious speed is judged over the last second
SERIES_LATE = 5.0  # s: a [[series]]'s spurious speed over its last 5 s
SERIES_FIT_FROM = 5.0  # s: its kinetic-energy growth rate fitted from here to the end
SERIES_KEYS = {"name", "scene", "set", "dr", "levels", "why"}


def last_snapshot(folder):
    files = sorted((folder / "snapshots").glob("snap_*.h5"))
    with h5py.File(files[-1], "r") as f:
        return f["position"][:, :2], f["pressure"][:], f["kind"][:], f["free_surface"][:]


def speed_history(folder):
    t, speed, _ = energy_history(folder)
    return t, speed


def energy_history(folder):
    """time, max |u| and kinetic energy of every step (diagnostics.csv)"""
    with (folder / "diagnostics.csv").open() as f:
        rows = list(csv.DictReader(f))
    return tuple(np.array([float(r[k]) for r in rows]) for k in ("time", "max_speed", "kinetic_energy"))


def growth_rate(t, energy, t_from):
    """least-squares slope of ln E_k against t over t >= t_from (1/s)"""
    keep = (t >= t_from) & (energy > 0)
    return float(np.polyfit(t[keep], np.log(energy[keep]), 1)[0])


def evaluate_series(case, ctx, series, wave_speed, measured, ax):
    """Checks, table rows and runs of one [[series]]: the tank with the scene changes of `set`, at its
    own dr ladder; measured per level: the spurious speed over the last SERIES_LATE seconds (finest
    level) and the kinetic energy's growth rate from SERIES_FIT_FROM to the end."""
    where = f"{case.folder / 'case.toml'} [[series]] {series.get('name', '')}"
    require_keys(series, SERIES_KEYS, where, required=SERIES_KEYS - {"scene"})
    label = series["name"]
    scene = case.folder / series.get("scene", case.scenes[0].name)
    if scene not in case.scenes:
        raise CaseError(f"{where}: scene '{series['scene']}' is not among [case] scenes")
    levels = series["dr"][: series["levels"][ctx.tier]]
    h_over_dr = case.data["ladder"]["h_over_dr"]
    runs = ctx.runner.run_all([RunRequest("run", scene, tuple(series["set"]) + (f"numerics.dr={d!r}", f"numerics.h_over_dr={h_over_dr}"))
                               for d in levels])
    checks, rows = [], []
    late = None
    for d, r in zip(levels, runs):
        level = f"{label}, dr = {d}"
        if not r.ok:
            checks.append(failed(case.name, f"{level}: run completes", r.cause))
            continue
        t, speed, energy = energy_history(r.folder)
        late = float(speed[t >= t[-1] - SERIES_LATE].max() / wave_speed)
        rate = growth_rate(t, energy, SERIES_FIT_FROM)
        measured.setdefault("water: kinetic energy growth rate (1/s)", {})[level] = Noted(rate, series["why"])
        rows.append([label, d, int(r.summary["n_particles"]), int(r.summary["n_steps"]), late, rate,
                     float(energy[-1])] + cost_cells(r))
        ax.semilogy(t, speed / wave_speed, lw=1, ls="--", label=level)
    if runs and runs[-1].ok:
        measured.setdefault("water: spurious speed, last 5 s, finest level", {})[label] = Noted(late, f"dr = {levels[-1]}")
    return checks, rows, runs


def evaluate(case, ctx) -> CaseResult:
    dr, runs, failure = run_ladder(case, ctx)
    if failure:
        return failure
    scene = resolved(runs[0])
    rho, g = scene["fluid_properties"]["rho"], -scene["fluid_properties"]["gravity"][1]
    depth = scene["initial"]["hydrostatic_level"]
    wave_speed = np.sqrt(g * depth)
    p_errors, late, whole = [], [], []
    fig, (ax_p, ax_u, ax_e) = plt.subplots(1, 3, figsize=(14, 4))
    for d, r in zip(dr, runs):
        x, p, kind, surface = last_snapshot(r.folder)
        inner = (kind == 0) & (surface == 0)
        exact = rho * g * (depth - x[inner, 1])
        p_errors.append(float(np.sqrt(np.mean((p[inner] - exact) ** 2)) / (rho * g * depth)))
        t, speed = speed_history(r.folder)
        late.append(float(speed[t >= t[-1] - LATE].max() / wave_speed))
        whole.append(float(speed.max() / wave_speed))
        ax_p.plot(p[inner] / (rho * g * depth), x[inner, 1] / depth, ".", ms=2, label=f"dr = {d}")
        ax_u.semilogy(t, speed / wave_speed, lw=1, label=f"dr = {d}")
    zz = np.linspace(0, 1, 11)
    ax_p.plot(1 - zz, zz, "k-", lw=1, label="rho g (d - z)")
    ax_p.set_xlabel("p / (rho g d)")
    ax_p.set_ylabel("z / d")
    ax_p.legend(fontsize=8)
    bound = next(e["bound"] for e in case.data["expect"] if e["quantity"] == "spurious speed, last second")
    ax_u.axhline(bound, color="k", ls="--", lw=1, label="bound (finest, last second)")
    ax_u.set_xlabel("t (s)")
    ax_u.set_ylabel("max |u| / sqrt(g d)")
    ax_u.legend(fontsize=8)
    convergence(ax_e, dr, p_errors, "pressure rel. L2 error", slope=1.0)
    ax_e.set_xlabel("dr (m)")
    fig.tight_layout()
    fig_path = ctx.figure_dir / "hydrostatic_tank.png"
    fig.savefig(fig_path, dpi=110)
    measured = {"pressure": Ladder(dr, p_errors), "spurious speed, last second": Ladder(dr, late),
                "spurious speed, whole run": Ladder(dr, whole)}
    series_checks, series_rows, series_runs = [], [], []
    for series in case.data.get("series", []):
        c, rws, rns = evaluate_series(case, ctx, series, wave_speed, measured, ax_u)
        series_checks += c
        series_rows += rws
        series_runs += rns
    if series_rows:
        ax_u.legend(fontsize=7)
        fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    result = ladder_result(case, dr, runs, measured, [Figure("pressure profile, spurious speed, error ladder", fig_path)],
                           "pressure")
    result.checks.extend(series_checks)
    if series_rows:
        result.tables.append(Table(f"still water at other settings, 20 s ({SERIES_LATE:g} s: the last seconds judged)",
                                   ["series", "dr", "particles", "steps", f"max |u| / sqrt(g d), last {SERIES_LATE:g} s",
                                    f"E_k growth rate from t = {SERIES_FIT_FROM:g} s (1/s)", "E_k at the end (J/m)"]
                                   + COST_COLUMNS, series_rows))
        result = dataclasses.replace(result, cost=total_cost(runs + series_runs))
    return result
