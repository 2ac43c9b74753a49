"""Evaluation of the solitary wave over a flat bed (seed paper section 7.2, its flat-bed part): the
elevation gauges' eta(t) against the KdV solitary wave that the inlet imposes (eqs 32-33), the
celerity, the crest height against distance (with the laminar bottom boundary layer's decay,
Keulegan 1948, beside it), the shape at one gauge, the trailing tail, the mass ledger and the volume
that entered; and the reflection coefficient of the outlet conditions against a reference run in
the long flume."""

from __future__ import annotations

import csv
import math

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import require_keys  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import resolved  # noqa: E402

TABLES = {"ladder", "waves", "gauges", "reflection"}
LADDER_KEYS = {"dr", "h_over_dr", "levels"}
WAVE_KEYS = {"amplitudes_over_depth", "end", "tiers", "nu", "why_nu"}
GAUGE_KEYS = {"fit_from", "shape_at", "tail_at", "why"}
REFLECTION_KEYS = {"at", "outlets", "outlets_in", "amplitudes_over_depth", "levels", "why"}


def kdv(a, d, g):
    """k and C of the first-order solitary wave of amplitude a on depth d (solitary_wave.hpp)."""
    return math.sqrt(3.0 * a / (4.0 * d ** 3)), math.sqrt(g * (d + a))


def imposed_eta(t, a, d, g):
    """eta at the inlet, eq. (32): the crest 4 / k upstream at t = 0."""
    k, c = kdv(a, d, g)
    return a / np.cosh(4.0 - k * c * np.asarray(t)) ** 2


def undamped_eta(t, x, a, d, g):
    """The imposed wave carried unchanged to x: what a lossless flume would show at a gauge."""
    k, c = kdv(a, d, g)
    return a / np.cosh(4.0 - k * (c * np.asarray(t) - x)) ** 2


def kdv_second_order_rms(e):
    """rms over |phase| <= 2 of KdV's sech^2 against the second-order solitary wave of the same crest
    height e d (Grimshaw 1971: eta / e d = s^2 - (3/4) e s^2 t^2, s = sech, t = tanh of
    sqrt(3 e / 4) (1 - 5 e / 8) x / d), over the crest height: what separates the first- and second-
    order theories, which a first-order inlet cannot generate."""
    a1 = math.sqrt(0.75 * e)
    x = np.linspace(-2.0 / a1, 2.0 / a1, 4001)
    s, t = 1.0 / np.cosh(a1 * (1.0 - 0.625 * e) * x), np.tanh(a1 * (1.0 - 0.625 * e) * x)
    return float(np.sqrt(np.mean((1.0 / np.cosh(a1 * x) ** 2 - (s * s - 0.75 * e * s * s * t * t)) ** 2)))


def read_gauges(folder, name="eta"):
    """(t, x, elevation[t, x]) of an elevation probe."""
    with (folder / "probes" / f"{name}.csv").open() as f:
        rows = [(float(r["time"]), float(r["x"]), float(r["elevation"])) for r in csv.DictReader(f)]
    xs = sorted({r[1] for r in rows})
    times = sorted({r[0] for r in rows})
    ti, xi = {t: i for i, t in enumerate(times)}, {x: j for j, x in enumerate(xs)}
    out = np.full((len(times), len(xs)), np.nan)
    for t, x, e in rows:
        out[ti[t], xi[x]] = e
    return np.array(times), np.array(xs), out


def crest(t, eta):
    """(time, height) of the highest reading, refined by the parabola through it and its neighbours."""
    i = int(np.nanargmax(eta))
    if 0 < i < len(t) - 1:
        t3, e3 = t[i - 1:i + 2], eta[i - 1:i + 2]
        a, b, c = np.polyfit(t3 - t[i], e3, 2)
        if a < 0.0:
            tc = -b / (2.0 * a)
            if abs(tc) <= max(t[i + 1] - t[i], t[i] - t[i - 1]):
                return float(t[i] + tc), float(c - b * b / (4.0 * a))
    return float(t[i]), float(eta[i])


def ledger(folder, inlet="inlet"):
    with (folder / "mass_ledger.csv").open() as f:
        rows = list(csv.DictReader(f))
    closure = max(abs(float(r["closure"])) for r in rows) / float(rows[0]["initial_mass"])
    last = rows[-1]
    return float(last[f"{inlet}_in"]) - float(last[f"{inlet}_out"]), closure


def stray_steps(folder):
    with (folder / "diagnostics.csv").open() as f:
        rows = list(csv.DictReader(f))
    stray = sum(1 for r in rows if float(r["n_faster_than_bound"]) + float(r["n_above_bound"]) > 0)
    return stray, max(float(r["kinetic_energy"]) for r in rows)


def submerged_box_error(run, d, length, dr):
    """The largest |sum dr^2 w(y) / A - 1| over the snapshots, over the free particles in the fixed
    columns d <= x <= length - d: w = 1 below d / 2 - dr, falling linearly to 0 at d / 2 + dr (a hard
    top edge counted whole rows in or out where the wave lifts them: +2.5 % under the A = 0.1 d
    crest at dr = d / 10), A = the columns' width times the integral of w less the bed's half cell
    dr / 2 (case.toml)."""
    x0, x1 = (math.floor(d / dr) + 0.5) * dr, (math.floor((length - d) / dr) + 0.5) * dr
    mid = 0.5 * d
    area = (x1 - x0) * (mid - 0.5 * dr)  # the integral of w from the bed: mid, less dr / 2
    worst = 0.0
    for path in sorted((run.folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            free = f["kind"][:] == 0
            x = f["position"][:][free]
        inside = (x[:, 0] >= x0) & (x[:, 0] < x1)
        weight = np.clip((mid + dr - x[inside, 1]) / (2.0 * dr), 0.0, 1.0)
        error = float(np.sum(weight)) * dr * dr / area - 1.0
        worst = error if abs(error) > abs(worst) else worst
    return worst


def measure(run, amplitude, gauges):
    """Everything the flat-bed checks need from one run of the long flume."""
    scene = resolved(run)
    g, rho = -scene["fluid_properties"]["gravity"][1], scene["fluid_properties"]["rho"]
    d = scene["initial"]["hydrostatic_level"]
    t, xs, level = read_gauges(run.folder)
    eta = level - d
    crests = [crest(t, eta[:, j]) for j in range(len(xs))]
    tc, ac = np.array([c[0] for c in crests]), np.array([c[1] for c in crests])
    fit = xs >= gauges["fit_from"] - 1e-12
    c_fit = float(np.polyfit(tc[fit], xs[fit], 1)[0])
    a_mean = float(np.mean(ac[fit]))
    slope = float(np.polyfit(xs[fit] / d, ac[fit] / amplitude, 1)[0])  # d(A/A0)/d(x/d)
    nu = scene["fluid_properties"]["nu"]
    keulegan = math.sqrt(nu / (math.sqrt(g) * d ** 1.5)) / 12.0  # Keulegan 1948, bed only, no side walls
    keulegan_loss = 4.0 * keulegan * (a_mean / d) ** 0.25 * a_mean / amplitude  # -d(A/A0)/d(x/d) at a_mean
    # shape at one gauge: KdV of the measured crest height, centred on the measured crest
    j = int(np.argmin(np.abs(xs - gauges["shape_at"])))
    k_j, c_j = kdv(ac[j], d, g)
    phase = k_j * c_j * (t - tc[j])
    window = np.abs(phase) <= 2.0
    shape = float(np.sqrt(np.mean((eta[window, j] - ac[j] / np.cosh(phase[window]) ** 2) ** 2)) / ac[j])
    shape_theory = kdv_second_order_rms(ac[j] / d)
    # trailing tail: after the crest, where sech^2 of the phase is below 0.01
    jt = int(np.argmin(np.abs(xs - gauges["tail_at"])))
    k_t, c_t = kdv(ac[jt], d, g)
    behind = t >= tc[jt] + 3.0 / (k_t * c_t)
    tail = float(np.max(np.abs(eta[behind, jt])) / amplitude) if behind.any() else float("nan")
    entered, closure = ledger(run.folder)
    steps = np.linspace(0.0, float(t[-1]), 200001)
    imposed = rho * kdv(amplitude, d, g)[1] * float(np.trapz(imposed_eta(steps, amplitude, d, g), steps))
    n_stray, ke_max = stray_steps(run.folder)
    walls = next(b for b in scene["boundary"] if b["name"] == "walls")
    box_error = submerged_box_error(run, d, max(p[0] for p in walls["points"]), scene["numerics"]["dr"])
    return {"t": t, "xs": xs, "eta": eta, "tc": tc, "ac": ac, "d": d, "g": g, "nu": nu,
            "celerity": c_fit / math.sqrt(g * (d + a_mean)), "celerity_a0": c_fit / kdv(amplitude, d, g)[1],
            "loss": -slope, "keulegan_loss": keulegan_loss, "shape": shape, "shape_theory": shape_theory, "tail": tail, "closure": closure,
            "volume": entered / imposed, "stray": n_stray, "ke_max": ke_max, "box": box_error}


def reflection(out_run, ref_run, x_r):
    """R = max |eta_outlet - eta_reference| / incident crest height at the gauge x_r, over the
    reference run's time (the window in which nothing returns in the long flume)."""
    t_o, xs_o, e_o = read_gauges(out_run.folder)
    t_r, xs_r, e_r = read_gauges(ref_run.folder)
    jo, jr = int(np.argmin(np.abs(xs_o - x_r))), int(np.argmin(np.abs(xs_r - x_r)))
    n = min(len(t_o), len(t_r))
    if not np.allclose(t_o[:n], t_r[:n], rtol=0.0, atol=1e-9):
        # the two runs' steps differ (dt from the velocities): compare on the reference's times
        diff = np.interp(t_r, t_o, e_o[:, jo]) - e_r[:, jr]
    else:
        diff = e_o[:n, jo] - e_r[:n, jr]
    d = resolved(ref_run)["initial"]["hydrostatic_level"]
    _, incident = crest(t_r, e_r[:, jr] - d)
    return float(np.nanmax(np.abs(diff)) / incident), t_r[: len(diff)], diff / incident


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    ladder, waves, gauges = case.data["ladder"], case.data["waves"], case.data["gauges"]
    require_keys(ladder, LADDER_KEYS, f"{path} [ladder]", required=LADDER_KEYS)
    require_keys(waves, WAVE_KEYS, f"{path} [waves]", required=WAVE_KEYS)
    require_keys(gauges, GAUGE_KEYS, f"{path} [gauges]", required=GAUGE_KEYS)
    refl = case.data["reflection"]
    require_keys(refl, REFLECTION_KEYS, f"{path} [reflection]", required=REFLECTION_KEYS)
    name = case.name
    levels = ladder["dr"][: ladder["levels"][ctx.tier]]
    ratios = waves["tiers"][ctx.tier]

    def settings(dr, ratio, end, depth=0.5):
        return (f"numerics.dr={dr}", f"numerics.h_over_dr={ladder['h_over_dr']}", f"fluid_properties.nu={waves['nu']}",
                f"boundary.1.amplitude={ratio * depth}", f"time.end={end}")

    end_of = dict(zip(waves["amplitudes_over_depth"], waves["end"]))
    requests = {(r, dr): RunRequest("run", case.scenes[0], settings(dr, r, end_of[r])) for r in ratios for dr in levels}
    r_levels = levels[: refl["levels"][ctx.tier]]
    r_ratios = refl["amplitudes_over_depth"][ctx.tier]
    outlet_requests = {}
    for r in r_ratios:
        for dr in r_levels:
            for label in refl["outlets_in"][ctx.tier]:
                outlet_requests[(label, r, dr)] = RunRequest("run", case.scenes[1],
                                                             settings(dr, r, end_of[r]) + tuple(refl["outlets"][label]))
    keys, out_keys = list(requests), list(outlet_requests)
    runs = dict(zip(keys, ctx.runner.run_all([requests[k] for k in keys])))
    out_runs = dict(zip(out_keys, ctx.runner.run_all([outlet_requests[k] for k in out_keys])))
    bad = [r for r in list(runs.values()) if not r.ok]
    if bad:
        return CaseResult(name, case.kind, case.claim, [failed(name, "runs", bad[0].cause)])

    labels = {r: f"A/d = {r:g}" for r in ratios}
    quantities = ("|C / sqrt(g (d + A)) - 1|", "crest-height loss per d", "shape rms / KdV-second-order rms",
                  "trailing tail max |eta| / A", "mass ledger closure", "volume in / (rho C int eta dt)",
                  "steps with stray particles", "submerged box mass error")
    measured = {q: {} for q in quantities}
    measured["|loss change to the next finer level| per d"] = {}
    measured["1 - volume in / (rho C int eta dt)"] = {}
    measured["crest-height loss per d / Keulegan's"] = {}
    rows = []
    fig_g, axes_g = plt.subplots(len(ratios), 1, figsize=(10, 3.6 * len(ratios)), squeeze=False)
    fig_a, ax_a = plt.subplots(figsize=(7, 4.5))
    results = {}
    for ri, r in enumerate(ratios):
        per_level = []
        for li, dr in enumerate(levels):
            run = runs[(r, dr)]
            scene = resolved(run)
            amplitude = scene["boundary"][1]["amplitude"]
            m = measure(run, amplitude, gauges)
            results[(r, dr)] = m
            per_level.append(m)
            rows.append([labels[r], dr, int(run.summary["n_particles"]), int(run.summary["n_steps"]), m["celerity"] - 1.0,
                         m["celerity_a0"] - 1.0, m["loss"], m["keulegan_loss"], m["shape"], m["shape_theory"], m["tail"],
                         m["volume"],
                         m["closure"], m["stray"], m["box"]] + cost_cells(run))
            style = "-" if li == len(levels) - 1 else ":"
            ax_a.plot(m["xs"] / m["d"], m["ac"] / amplitude, marker="o", ls=style, color=f"C{ri}", label=f"{labels[r]}, dr = {dr}")
            if li == len(levels) - 1:
                ax = axes_g[ri][0]
                for j, x in enumerate(m["xs"]):
                    ax.plot(m["t"], m["eta"][:, j] / amplitude, color=f"C{j}", lw=1.0, label=f"x = {x / m['d']:g} d")
                    ax.plot(m["t"], undamped_eta(m["t"], x, amplitude, m["d"], m["g"]) / amplitude, color=f"C{j}", lw=0.7,
                            ls="--")
                ax.set_title(f"{labels[r]}, dr = {dr} (d / {m['d'] / dr:g}): measured (solid), the imposed KdV wave "
                             f"carried without loss (dashed)", fontsize=9)
                ax.set_xlabel("t (s)")
                ax.set_ylabel("eta / A")
                ax.legend(fontsize=7, ncol=3)
        lab = labels[r]
        for q, key in zip(quantities, ("celerity", "loss", "shape", "tail", "closure", "volume", "stray", "box")):
            values = [abs(m[key] - 1.0) if key == "celerity" else m["shape"] / m["shape_theory"] if key == "shape"
                      else abs(m[key]) if key == "box" else m[key] for m in per_level]
            measured[q][lab] = Ladder(levels, values)
        measured["1 - volume in / (rho C int eta dt)"][lab] = Ladder(levels, [1.0 - m["volume"] for m in per_level])
        # one value per pair of neighbouring levels, labelled by the coarser (none with one level)
        measured["|loss change to the next finer level| per d"][lab] = Ladder(
            levels[:-1], [abs(a["loss"] - b["loss"]) for a, b in zip(per_level, per_level[1:])])
        measured["crest-height loss per d / Keulegan's"][lab] = Ladder(
            levels, [m["loss"] / m["keulegan_loss"] for m in per_level])
        m = per_level[-1]
        x = np.linspace(0.0, float(m["xs"][-1]) / m["d"], 100)
        a0 = r
        k = math.sqrt(m["nu"] / (math.sqrt(m["g"]) * m["d"] ** 1.5)) / 12.0
        ax_a.plot(x, (a0 ** -0.25 + k * x) ** -4 / a0, color=f"C{ri}", lw=0.8, ls="-.",
                  label=f"{labels[r]}: Keulegan's laminar bed layer from x = 0")
    ax_a.set_xlabel("x / d")
    ax_a.set_ylabel("crest height / A")
    ax_a.legend(fontsize=7)
    fig_a.tight_layout()
    fig_g.tight_layout()
    gauge_path, crest_path = ctx.figure_dir / "solitary_wave_gauges.png", ctx.figure_dir / "solitary_wave_crest.png"
    fig_g.savefig(gauge_path, dpi=100)
    fig_a.savefig(crest_path, dpi=110)
    plt.close(fig_g)
    plt.close(fig_a)

    # reflection: the outlet flume against the long flume's run of the same amplitude and level
    measured["R"] = {}
    r_rows = []
    fig_r, ax_r = plt.subplots(figsize=(8, 4.5))
    for (label, r, dr), run in out_runs.items():
        at = f"{label}, A/d = {r:g}, dr = {dr}"
        if not run.ok:
            r_rows.append([label, labels[r], dr, int(run.summary.get("n_particles", 0)), int(run.summary.get("n_steps", 0)),
                           float("nan"), f"failed: {run.cause}"] + cost_cells(run))
            measured["R"][at] = float("nan")
            continue
        value, t, diff = reflection(run, runs[(r, dr)], refl["at"])
        measured["R"][at] = value
        r_rows.append([label, labels[r], dr, int(run.summary["n_particles"]), int(run.summary["n_steps"]), value, ""]
                      + cost_cells(run))
        ax_r.plot(t, diff, lw=1.0, label=at)
    ax_r.set_xlabel("t (s)")
    ax_r.set_ylabel(f"(eta_outlet - eta_reference) / incident crest, x = {refl['at']:g} m")
    ax_r.legend(fontsize=7)
    fig_r.tight_layout()
    refl_path = ctx.figure_dir / "solitary_wave_reflection.png"
    fig_r.savefig(refl_path, dpi=110)
    plt.close(fig_r)

    table = Table("flat bed, per amplitude and level (loss: -d(A/A0)/d(x/d), fitted over the gauges from "
                  f"x = {gauges['fit_from']:g} m; Keulegan's at the mean crest height there)",
                  ["wave", "dr", "particles", "steps", "C / sqrt(g (d + A_measured)) - 1", "C / sqrt(g (d + A0)) - 1",
                   "loss per d", "Keulegan's loss per d", "shape rms / A", "KdV / 2nd-order rms", "tail / A", "volume in / imposed",
                   "ledger closure", "steps with stray particles", "submerged box mass error"] + COST_COLUMNS, rows)
    r_table = Table(f"reflection at x = {refl['at']:g} m: R = max |eta_outlet - eta_reference| / incident crest",
                    ["outlet", "wave", "dr", "particles", "steps", "R", "note"] + COST_COLUMNS, r_rows)
    all_runs = list(runs.values()) + list(out_runs.values())
    return CaseResult(name, case.kind, case.claim, [],
                      [Figure("eta at each gauge against the imposed KdV wave carried without loss", gauge_path),
                       Figure("crest height against distance, per resolution, with Keulegan's laminar decay", crest_path),
                       Figure("reflected signal per outlet (outlet run minus the long flume's)", refl_path)],
                      [table, r_table], total_cost(all_runs), measured=measured)
