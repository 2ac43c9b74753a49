"""Evaluation of the dam break against Martin & Moyce (1952): surge front and residual column height
over time, at each level of a resolution ladder, with the measurements' pass bands shaded; case.toml
judges them."""

from __future__ import annotations

import csv
import math
import re

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import CaseError, reference_path, require_keys  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.expect import Ladder, Noted  # noqa: E402
from sluice_vv.ladder import run_ladder  # noqa: E402
from sluice_vv.plots import pass_band  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import boundary, resolved  # noqa: E402
from sluice_vv.speed_accuracy import sample  # noqa: E402

TABLES = {"ladder", "window", "series"}
SERIES_KEYS = {"name", "scene", "a", "dr_over_a", "levels", "set", "compare", "why"}
FRONT_T_MAX = 3.0  # T: the front reaches x = 3.9 a; the tank's far wall is at 5 a
FRONT_T_COMPARE = 2.5
STRAY = "stray particle-steps before the surge reaches the far wall"


def band(case, quantity: str) -> float:
    """The bound of the first [[expect]] on quantity, for the figures' pass bands."""
    return next(e["bound"] for e in case.data["expect"] if e["quantity"] == quantity)


def tank(run) -> tuple[float, float]:
    """g and the far wall's x (the largest x of the boundary "tank"), from the resolved scene."""
    scene = resolved(run)
    return -scene["fluid_properties"]["gravity"][1], max(p[0] for p in boundary(scene, "tank"))


def read_reference(path):
    """Columns of a reference CSV (comment lines first, then a header); empty cells are NaN."""
    with path.open() as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {k: np.array([float(r[k]) if r[k] else np.nan for r in rows]) for k in rows[0]}


def history(folder, dr, a):
    """(t, front x, column height) at every snapshot, from the XDMF index; a: the column width."""
    text = (folder / "snapshots.xmf").read_text()
    times = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', text)]
    files = re.findall(r'(snapshots/snap_\d+\.h5):/position', text)
    out = []
    for t, name in zip(times, files):
        with h5py.File(folder / name, "r") as f:
            x, kind = f["position"][:, :2], f["kind"][:]
        fluid = x[kind == 0]
        front = fluid[fluid[:, 1] < 3 * dr, 0].max()
        band = fluid[(fluid[:, 0] >= 0.05 * a) & (fluid[:, 0] <= 0.15 * a)]
        out.append((t, front, band[:, 1].max() if len(band) else np.nan))
    return np.array(out)


def stray_before_impact(folder, h, far_wall):
    """Stray particle-steps (faster than the scene's speed bound or above its elevation bound, from
    diagnostics.csv) before the front reaches the far wall (the snapshot history h), and that time."""
    with (folder / "diagnostics.csv").open() as f:
        rows = list(csv.DictReader(f))
    reached = h[h[:, 1] >= far_wall, 0]
    t_impact = float(reached[0]) if len(reached) else float(h[-1, 0])
    stray = sum(int(r["n_faster_than_bound"]) + int(r["n_above_bound"]) for r in rows if float(r["time"]) < t_impact)
    return stray, t_impact


def errors_against_measurements(h, a, g, refs, tau_max):
    """(max |Z - Z_exp| up to FRONT_T_MAX, max |H - H_exp| up to tau_max) of one history."""
    G = g  # noqa: N806 - as in T = t sqrt(2 G / a)
    (T_exp, Z_exp), (tau_exp, H_exp) = refs
    T, Z = h[:, 0] * np.sqrt(2 * G / a), h[:, 1] / a
    tau, H = h[:, 0] * np.sqrt(G / a), h[:, 2] / (2 * a)
    cmp_front = T_exp[T_exp <= min(FRONT_T_MAX, T[-1])]
    front = float(np.max(np.abs(np.interp(cmp_front, T, Z) - Z_exp[: len(cmp_front)])))
    cmp_height = tau_exp <= min(tau[-1], tau_max)
    height = float(np.max(np.abs(np.interp(tau_exp[cmp_height], tau, H) - H_exp[cmp_height])))
    return front, height


def front_error_after_gate_delay(h, a, g, refs):
    """(max |Z(T - s) - Z_exp(T)|, s) for the constant delay s in [0, 0.6] of T that fits best: the
    experiment's gate took a finite time to open, which a simulation started at rest does not have."""
    G = g  # noqa: N806
    (T_exp, Z_exp), _ = refs
    T, Z = h[:, 0] * np.sqrt(2 * G / a), h[:, 1] / a
    best = (math.inf, 0.0)
    for delay in np.linspace(0.0, 0.6, 61):
        keep = (T_exp - delay >= 0.0) & (T_exp <= FRONT_T_MAX) & (T_exp - delay <= T[-1])
        if keep.any():
            best = min(best, (float(np.max(np.abs(np.interp(T_exp[keep] - delay, T, Z) - Z_exp[keep]))), float(delay)))
    return best


def evaluate_series(case, ctx, series, refs, tau_max, measured, axes):
    """Checks, table rows and runs of one [[series]] (its measurements into measured): another scene
    or shape of the dam break, run at
    its dr / a ladder; it must run to its end time with no stray particle before the surge reaches
    the far wall, and where compare is true its finest level is held to the same bands."""
    where = f"{case.folder / 'case.toml'} [[series]] {series.get('name', '')}"
    require_keys(series, SERIES_KEYS, where, required={"name", "scene", "a", "dr_over_a", "levels", "why"})
    a, label = float(series["a"]), series["name"]
    scene = case.folder / series["scene"]
    if scene not in case.scenes:
        raise CaseError(f"{where}: scene '{series['scene']}' is not among [case] scenes")
    levels = series["dr_over_a"][: series["levels"][ctx.tier]]
    runs = ctx.runner.run_all([RunRequest("run", scene, tuple(series.get("set", [])) + (f"numerics.dr={f * a!r}",))
                               for f in levels])
    checks, rows, name = [], [], case.name
    for f, r in zip(levels, runs):
        level = f"{label}, dr = {f} a"
        if not r.ok:
            checks.append(failed(name, f"{level}: run completes", r.cause))
            continue
        G, far_wall = tank(r)  # noqa: N806
        h = history(r.folder, f * a, a)
        stray, t_impact = stray_before_impact(r.folder, h, far_wall - 3 * f * a)
        measured[STRAY][level] = Noted(stray, f"physical_bounds of {series['scene']}, until t = {t_impact:.3g} s; {series['why']}")
        front = height = delayed = delay = None
        if series.get("compare", False):
            front, height = errors_against_measurements(h, a, G, refs, tau_max)
            delayed, delay = front_error_after_gate_delay(h, a, G, refs)
            axes[0].plot(h[:, 0] * np.sqrt(2 * G / a), h[:, 1] / a, "--", lw=1.2, label=f"{label}, dr = {f} a")
            axes[1].plot(h[:, 0] * np.sqrt(G / a), h[:, 2] / (2 * a), "--", lw=1.2, label=f"{label}, dr = {f} a")
        rows.append([label, f, int(r.summary["n_particles"]), int(r.summary["n_steps"]), float(r.summary["time"]),
                     t_impact, stray, front, delayed, delay, height] + cost_cells(r))
    if series.get("compare", False) and runs[-1].ok:
        front, delayed, delay, height = rows[-1][7:11]
        finest = f"dr = {levels[-1]} a"
        measured.setdefault("front: max |Z - Z_exp|, finest level", {})[label] = Noted(front, finest)
        measured.setdefault("front after the best gate delay: max |Z(T - s) - Z_exp|, finest", {})[label] = \
            Noted(delayed, f"best delay s = {delay:.2f} in T")
        measured.setdefault(f"column height: max |H - H_exp| for tau <= {tau_max}, finest", {})[label] = Noted(height, finest)
    return checks, rows, runs


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    require_keys(case.data["window"], {"height_tau_max", "why_height_tau_max"}, f"{path} [window]", required={"height_tau_max"})
    tau_max = case.data["window"]["height_tau_max"]
    height_quantity = f"column height: max |H - H_exp| for tau <= {tau_max}"
    name = case.name
    refs = case.data["case"]["references"]
    front_ref = read_reference(reference_path(case.folder, refs[0], str(path)))
    height_ref = read_reference(reference_path(case.folder, refs[1], str(path)))
    dr, runs, failure = run_ladder(case, ctx)
    if failure:
        return failure
    G, far_wall = tank(runs[0])  # noqa: N806 - the claim's g
    column = resolved(runs[0])["fluid"][0]["box"]
    A = column["max"][0] - column["min"][0]  # noqa: N806 - the column's width a
    T_exp, Z_exp = front_ref["T_ocellaris"], front_ref["Z"]
    tau_exp, H_exp = height_ref["tau"], height_ref["H"]
    fig, (ax_front, ax_height) = plt.subplots(1, 2, figsize=(11, 4))
    keep = T_exp <= FRONT_T_MAX
    front_band, height_band = band(case, "front: max |Z - Z_exp|"), band(case, height_quantity)
    pass_band(ax_front, T_exp[keep], Z_exp[keep] - front_band, Z_exp[keep] + front_band)
    ax_front.plot(T_exp, Z_exp, "ko", ms=4, label="Martin & Moyce 1952")
    rows, front_errors, height_errors, fronts_at, late_height = [], [], [], [], []
    measured = {STRAY: {}}
    for d, r in zip(dr, runs):
        h = history(r.folder, d, A)
        T, Z = h[:, 0] * np.sqrt(2 * G / A), h[:, 1] / A
        tau, H = h[:, 0] * np.sqrt(G / A), h[:, 2] / (2 * A)
        front_error, height_error = errors_against_measurements(h, A, G, ((T_exp, Z_exp), (tau_exp, H_exp)), tau_max)
        front_errors.append(front_error)
        height_errors.append(height_error)
        late = (tau_exp > tau_max) & (tau_exp <= tau[-1])
        late_height.append(float(np.max(np.abs(np.interp(tau_exp[late], tau, H) - H_exp[late]))) if late.any() else None)
        fronts_at.append(float(np.interp(FRONT_T_COMPARE, T, Z)))
        stray, t_impact = stray_before_impact(r.folder, h, far_wall - 3 * d)
        measured[STRAY][f"dr = {d} a"] = Noted(stray, f"until t = {t_impact:.3g} s")
        rows.append([d, int(r.summary["n_particles"]), int(r.summary["n_steps"]), front_errors[-1], height_errors[-1],
                     late_height[-1], fronts_at[-1]] + cost_cells(r))
        ax_front.plot(T, Z, "-", lw=1.2, label=f"sluice, dr = {d} a")
        ax_height.plot(tau, H, "-", lw=1.2, label=f"sluice, dr = {d} a")
    series_checks, series_rows, series_runs = [], [], []
    for series in case.data.get("series", []):
        c, rws, rns = evaluate_series(case, ctx, series, ((T_exp, Z_exp), (tau_exp, H_exp)), tau_max, measured,
                                      (ax_front, ax_height))
        series_checks += c
        series_rows += rws
        series_runs += rns
    keep_h = tau_exp <= tau[-1]
    pass_band(ax_height, tau_exp[keep_h], H_exp[keep_h] - height_band, H_exp[keep_h] + height_band)
    ax_height.plot(tau_exp, H_exp, "ko", ms=4, label="Martin & Moyce 1952")
    ax_front.set(xlabel="T = t sqrt(2g/a)", ylabel="Z = x_front / a", xlim=(0, FRONT_T_MAX + 0.3))
    ax_height.set(xlabel="tau = t sqrt(g/a)", ylabel="H = h / (2a)", xlim=(0, tau[-1] + 0.2))
    ax_front.legend(fontsize=8)
    ax_height.legend(fontsize=8)
    fig.tight_layout()
    fig_path = ctx.figure_dir / "dam_break.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    measured["front: max |Z - Z_exp|"] = Ladder(dr, front_errors)
    measured[height_quantity] = Ladder(dr, height_errors)
    if len(dr) >= 2:
        measured["front error: finest / coarsest"] = front_errors[-1] / front_errors[0]
        measured[f"front at T = {FRONT_T_COMPARE:g}: change between the two finest levels"] = abs(fronts_at[-1] - fronts_at[-2])
    tables = [Table("levels", ["dr / a", "particles", "steps", "max |Z - Z_exp|", f"max |H - H_exp| (tau <= {tau_max})",
                                      "max |H - H_exp| (later, not checked)", "Z at T = 2.5"]
                    + COST_COLUMNS, rows)]
    if series_rows:
        tables.append(Table("other scales and shapes", ["series", "dr / a", "particles", "steps", "end time (s)",
                                                        "far wall reached (s)", "stray particle-steps before",
                                                        "max |Z - Z_exp|", "same after the best delay", "delay (T)",
                                                        "max |H - H_exp|"] + COST_COLUMNS, series_rows))
    samples = [sample(r, {"dr": d}, e, "max |Z - Z_exp|") for d, r, e in zip(dr, runs, front_errors)]
    return CaseResult(name, case.kind, case.claim, series_checks,
                      [Figure("surge front and residual column height vs Martin & Moyce (1952)", fig_path)],
                      tables, total_cost(runs + series_runs), samples, measured=measured)
