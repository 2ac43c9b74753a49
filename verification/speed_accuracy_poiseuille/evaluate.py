"""Evaluation of the speed-accuracy sweep: one run per (dr, knob value), its error against the exact
start-up profile of the periodic Poiseuille channel; the harness adds the error-vs-cost figure, the
Pareto table and the cheapest setting meeting [speed_accuracy] target_error."""

from __future__ import annotations

import tomllib

import h5py
import numpy as np

from sluice_vv.cases import CaseError, require_keys
from sluice_vv.checks import at_most
from sluice_vv.expect import Ladder
from sluice_vv.report import CaseResult, Table
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost
from sluice_vv.speed_accuracy import answer, sample
from sluice_vv.sweep import overrides, tier_values, validate_axis

TABLES = {"sweep", "knob", "viscous_step"}
N_MODES = 400  # odd sine modes of the start-up series; the n-th decays as exp(-n^2 pi^2 nu t / H^2)


def exact_startup(y, t, g, nu, height):
    """u_x(y, t) from rest: the steady g y (H - y) / (2 nu) minus its decaying sine series."""
    u = g / (2.0 * nu) * y * (height - y)
    for n in range(1, 2 * N_MODES, 2):
        k = n * np.pi / height
        u -= 4.0 * g * height**2 / (nu * n**3 * np.pi**3) * np.sin(k * y) * np.exp(-nu * k * k * t)
    return u


def profile_error(run) -> float:
    """Relative L2 error of u_x over the free particles in the last snapshot."""
    with (run.folder / "resolved_scene.toml").open("rb") as f:
        scene = tomllib.load(f)
    g, nu = scene["fluid_properties"]["gravity"][0], scene["fluid_properties"]["nu"]
    height = max(p[1] for b in scene["boundary"] for p in b["points"])
    snap = sorted((run.folder / "snapshots").glob("snap_*.h5"))[-1]
    with h5py.File(snap, "r") as f:
        y, u, free, t = f["position"][:, 1], f["velocity"][:, 0], f["kind"][:] == 0, run.summary["time"]
    ref = exact_startup(y[free], t, g, nu, height)
    return float(np.sqrt(np.sum((u[free] - ref) ** 2) / np.sum(ref**2)))


def settings_list(case, tier):
    """(settings, overrides) per run: every knob value at every dr, the other knobs at their base."""
    path = case.folder / "case.toml"
    require_keys(case.data["sweep"], {"dr", "fixed"}, f"{path} [sweep]", required={"dr"})
    knobs = case.data["knob"]
    for i, k in enumerate(knobs):
        validate_axis(k, f"{path} [[knob]] {i}")
        if "base" not in k:
            raise CaseError(f"{path} [[knob]] {i}: key 'base' is missing")
    base = {k["name"]: k["base"] for k in knobs}
    variants = [dict(base)] + [dict(base, **{k["name"]: v}) for k in knobs for v in k["values"]]
    out = []
    for dr in tier_values(case.data["sweep"]["dr"], tier):
        for v in variants:
            sets = [f"numerics.dr={dr}"] + list(case.data["sweep"].get("fixed", []))
            for k in knobs:
                sets += overrides(k, v[k["name"]])
            out.append(({"dr": dr, **v}, tuple(sets)))
    return out


def row_means(run, dr: float) -> dict[int, float]:
    """Mean u_x of the free particles per lattice row (the rows of the first snapshot, y = y_0 + k dr)
    in the last snapshot."""
    snaps = sorted((run.folder / "snapshots").glob("snap_*.h5"))
    with h5py.File(snaps[0], "r") as f:
        y0 = f["position"][:, 1][f["kind"][:] == 0]
    offset = float(np.median(y0 / dr - np.rint(y0 / dr)))  # the lattice's rows off the multiples of dr
    with h5py.File(snaps[-1], "r") as f:
        y, u, free = f["position"][:, 1], f["velocity"][:, 0], f["kind"][:] == 0
    rows = np.rint(y[free] / dr - offset).astype(int)
    return {int(k): float(np.mean(u[free][rows == k])) for k in np.unique(rows)}


def temporal_error(run, reference, dr: float) -> float:
    """Relative L2 difference of the row means of u_x to the reference run's (same dr)."""
    a, b = row_means(run, dr), row_means(reference, dr)
    if set(a) != set(b):
        raise CaseError(f"{run.folder}: lattice rows {sorted(set(a) ^ set(b))} differ from the reference's")
    num = sum((a[k] - b[k]) ** 2 for k in b)
    return float(np.sqrt(num / sum(v * v for v in b.values())))


def viscous_step_plan(table):
    """(label, factor, overrides): explicit at dt_e, implicit at f dt_e, the implicit reference."""
    require_keys(table, {"dr", "nu", "gravity_x", "fixed", "dt_factors", "reference_factor"}, "[viscous_step]",
                 required={"dr", "nu", "gravity_x", "dt_factors", "reference_factor"})
    dr, nu = float(table["dr"]), float(table["nu"])
    dt_e = 0.125 * (2.0 * dr) ** 2 / nu  # the explicit limit at the default h = 2 dr
    base = [f"numerics.dr={dr}", f"fluid_properties.nu={nu}", f"fluid_properties.gravity=[{table['gravity_x']}, 0.0]"]
    base += list(table.get("fixed", []))
    implicit = ["time.viscous_step=implicit"]
    plan = [("explicit", 1.0, tuple(base))]
    for f in list(table["dt_factors"]) + [table["reference_factor"]]:
        plan.append(("implicit", float(f), tuple(base + implicit + [f"time.dt_max={f * dt_e:.10g}"])))
    return dt_e, plan


def viscous_step_study(case, ctx):
    """The implicit viscous step against the explicit one: runs, table, measured quantities."""
    table = case.data["viscous_step"]
    dt_e, plan = viscous_step_plan(table)
    runs = ctx.runner.run_all([RunRequest("run", case.scenes[0], sets) for _, _, sets in plan])
    dr = float(table["dr"])
    ok = all(r.ok for r in runs)
    reference = runs[-1]
    rows, series, temporal = [], {}, {}
    for (label, f, _), r in zip(plan, runs):
        err = profile_error(r) if r.ok else None
        terr = temporal_error(r, reference, dr) if (r.ok and reference.ok and r is not reference) else None
        if label == "implicit" and r is not reference:
            series[f], temporal[f] = err, terr
        rows.append([label, f, f * dt_e, int(r.summary.get("n_steps", 0)), err, terr, r.cause or "ok"] + cost_cells(r))
    explicit = runs[0]
    explicit_error = profile_error(explicit) if explicit.ok else None
    factors = [float(f) for f in table["dt_factors"]]
    measured = {}
    if ok:
        measured["viscous step: temporal error of the implicit step"] = Ladder([f * dt_e for f in factors],
                                                                               [temporal[f] for f in factors])
        measured["viscous step: error against the series (implicit)"] = Ladder([f * dt_e for f in factors],
                                                                               [series[f] for f in factors])
        measured["viscous step: error against the series, implicit / explicit, at dt_e"] = series[1.0] / explicit_error
        measured["viscous step: error against the series, implicit at 10 dt_e"] = series[10.0]
        measured["viscous step: steps, implicit at 10 dt_e / explicit"] = (
            runs[1 + factors.index(10.0)].summary["n_steps"] / explicit.summary["n_steps"])
    columns = ["viscous step", "dt / dt_e", "dt (s)", "steps", "rel. L2 error of u_x at t = 0.2",
               "temporal error (row means against the reference)", "outcome"] + COST_COLUMNS
    return runs, Table("viscous step (Re = 1 variant, dr = 0.05)", columns, rows), measured


def evaluate(case, ctx) -> CaseResult:
    name, metric = case.name, "rel. L2 error of u_x at t = 2"
    plan = settings_list(case, ctx.tier)
    runs = ctx.runner.run_all([RunRequest("run", case.scenes[0], sets) for _, sets in plan])
    samples, rows = [], []
    for (settings, _), r in zip(plan, runs):
        error = profile_error(r) if r.ok else None
        samples.append(sample(r, settings, error, metric))
        rows.append(list(settings.values()) + [int(r.summary.get("n_particles", 0)), int(r.summary.get("n_steps", 0)),
                                               samples[-1].error, r.cause or "ok"] + cost_cells(r))
    checks = []
    bad = [r for r in runs if not r.ok]
    checks.append(at_most(name, "runs failed", float(len(bad)), 0.0,
                          f"every setting of the sweep completes; first failure: {bad[0].cause}" if bad else
                          "every setting of the sweep completes"))
    target = case.data["speed_accuracy"]["target_error"]
    best = answer(samples, target)
    detail = (f"cheapest (wall time) setting meeting {target:g}: "
              + ", ".join(f"{k}={v}" for k, v in best.settings.items()) if best else
              f"no setting meets {target:g}")
    checks.append(at_most(name, "cheapest setting meeting the target: error", best.error if best else None, target,
                          f"{detail}; {case.data['speed_accuracy']['why']}"))
    base = [s for s in samples if all(s.settings[k["name"]] == k["base"] for k in case.data["knob"])]
    ratio = base[-1].error / base[0].error if len(base) >= 2 else None
    table = Table("runs", list(plan[0][0].keys()) + ["particles", "steps", metric, "outcome"] + COST_COLUMNS, rows)
    measured = {"refinement at the default knobs: error(finest dr) / error(coarsest dr)": ratio}
    tables = [table]
    if "viscous_step" in case.data:
        viscous_runs, viscous_table, viscous_measured = viscous_step_study(case, ctx)
        bad = [r for r in viscous_runs if not r.ok]
        checks.append(at_most(name, "viscous step: runs failed", float(len(bad)), 0.0,
                              f"every run of the viscous-step study completes; first failure: {bad[0].cause}" if bad else
                              "every run of the viscous-step study completes"))
        runs = list(runs) + list(viscous_runs)
        tables.append(viscous_table)
        measured.update(viscous_measured)
    return CaseResult(name, case.kind, case.claim, checks, [], tables, total_cost(runs), samples,
                      measured=measured)
