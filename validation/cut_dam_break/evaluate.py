"""Evaluation of the cut dam-break (seed paper section 7.1): the free surface in the cut domain
against the same column released in a long tank, the discharge through the dam site against the
non-cut run and Ritter's (8/27) sqrt(g) d^(3/2), and the mass ledger, over a resolution ladder."""

from __future__ import annotations

import csv
import math

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import require_keys  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.dam_site import (mean_rate, profile_distance, ritter_dam_site_end, ritter_discharge,  # noqa: E402
                                surface_height)
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import resolved  # noqa: E402
from sluice_vv.speed_accuracy import sample  # noqa: E402

TABLES = {"ladder", "outlet", "window"}
WINDOW_KEYS = {"distance_until", "why_distance_until", "discharge_from", "why_discharge_from", "compare_until",
               "why_compare_until"}


def t_plus(t, g, d):
    return np.asarray(t) * math.sqrt(g / d)  # eq. (31) as corrected in shared/seed/NOTES.md


def snapshots(folder):
    """(t, free-particle positions) of every snapshot."""
    out = []
    for path in sorted((folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            out.append((float(f.attrs["time"]), f["position"][:, :2][f["kind"][:] == 0]))
    return out


def outflow_volume(folder, rho):
    """(t, volume that has left through the dam site) of the cut run, from its mass ledger."""
    with (folder / "mass_ledger.csv").open() as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    out = np.array([float(r["dam_site_out"]) - float(r["dam_site_in"]) for r in rows]) / rho
    closure = max(abs(float(r["closure"])) for r in rows) / float(rows[0]["initial_mass"])
    return t, out, closure


def compare(cut_folder, ref_folder, d, window, rho, G, D):  # noqa: N803 - g and the column's d, as in the claim
    """The cut run against the non-cut one at spacing d: free-surface distance over time, the
    dam-site discharges over the window where Ritter holds, the ledger closure."""
    edges = np.arange(0.0, D + 1e-9, 2 * d)
    a, b = snapshots(cut_folder), snapshots(ref_folder)
    if [round(t, 9) for t, _ in a] != [round(t, 9) for t, _ in b]:
        raise ValueError(f"{cut_folder} and {ref_folder}: the snapshot times differ")
    times = np.array([t for t, _ in a])
    distance_mean, distance_max, ref_volume = [], [], []
    for (_, xa), (_, xb) in zip(a, b):
        mean, worst = profile_distance(surface_height(xa, edges, d), surface_height(xb[xb[:, 0] >= 0.0], edges, d))
        distance_mean.append(mean / D)
        distance_max.append(worst / D)
        ref_volume.append(np.count_nonzero(xb[:, 0] >= 0.0) * d * d)
    t_from, t_to = window["discharge_from"] / math.sqrt(G / D), ritter_dam_site_end(D, G)
    t_cut, out_cut, closure = outflow_volume(cut_folder, rho)
    judged = t_plus(times, G, D) <= window["distance_until"]
    # issue 13: the same measures up to t+ = compare_until (the runs must reach it)
    t_long = window["compare_until"] / math.sqrt(G / D)
    if times[-1] < t_long - 1e-9:
        raise ValueError(f"{cut_folder}: the run ends at t = {times[-1]:g}, before t+ = {window['compare_until']:g}")
    long = t_plus(times, G, D) <= window["compare_until"] + 1e-9
    return {
        "times": times, "distance_mean": np.array(distance_mean), "distance_max": np.array(distance_max),
        "worst_mean": float(np.max(np.array(distance_mean)[judged])), "worst_max": float(np.max(np.array(distance_max)[judged])),
        "q_cut": mean_rate(t_cut, out_cut, t_from, t_to), "q_ref": -mean_rate(times, np.array(ref_volume), t_from, t_to),
        "worst_mean_long": float(np.max(np.array(distance_mean)[long])),
        "q_cut_long": mean_rate(t_cut, out_cut, t_from, t_long),
        "q_ref_long": -mean_rate(times, np.array(ref_volume), t_from, t_long),
        "closure": closure, "t_cut": t_cut, "out_cut": out_cut, "ref_volume": np.array(ref_volume),
        "surfaces": (edges, a, b),
    }


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    window = case.data["window"]
    conditions = case.data["outlet"]["conditions"]
    require_keys(window, WINDOW_KEYS, f"{path} [window]", required=WINDOW_KEYS)
    ladder = case.data["ladder"]
    require_keys(ladder, {"dr", "h_over_dr", "levels"}, f"{path} [ladder]", required={"dr", "h_over_dr", "levels"})
    name = case.name
    levels = ladder["dr"][: ladder["levels"][ctx.tier]]
    settings = lambda d: (f"numerics.dr={d}", f"numerics.h_over_dr={ladder['h_over_dr']}")  # noqa: E731
    ref_runs = ctx.runner.run_all([RunRequest("run", case.scenes[1], settings(d)) for d in levels])
    cut_runs = {c: ctx.runner.run_all([RunRequest("run", case.scenes[0], settings(d) + (f'boundary.1.condition="{c}"',))
                                       for d in levels]) for c in conditions}
    bad = [r for r in ref_runs + [r for runs in cut_runs.values() for r in runs] if not r.ok]
    if bad:
        return CaseResult(name, case.kind, case.claim, [failed(name, "runs", bad[0].cause)])

    scene = resolved(ref_runs[0])
    rho, G, D = (scene["fluid_properties"]["rho"], -scene["fluid_properties"]["gravity"][1],  # noqa: N806
                 scene["initial"]["hydrostatic_level"])  # the column's height d, as wide as high
    q_ritter = ritter_discharge(G, D)
    until = window["distance_until"]
    distance = f"mean |h_cut - h_noncut| / d, worst for t+ <= {until:g}"
    until_long = window["compare_until"]
    distance_long = f"mean |h_cut - h_noncut| / d, worst for t+ <= {until_long:g}"
    discharge_long = f"|Q_cut / Q_noncut - 1| over {window['discharge_from']:g} <= t+ <= {until_long:g}"
    measured = {q: {} for q in (distance, "|Q_cut / Q_noncut - 1|", "|Q_cut / Q_Ritter - 1|", "mass ledger closure",
                                distance_long, discharge_long, "dr / d")}
    rows, samples = [], []
    fig, (ax_s, ax_d, ax_q) = plt.subplots(1, 3, figsize=(16, 4.5))
    for ci, c in enumerate(conditions):
        per_level = []
        for i, (d, cut, ref) in enumerate(zip(levels, cut_runs[c], ref_runs)):
            m = compare(cut.folder, ref.folder, d, window, rho, G, D)
            vs_ref, vs_ritter = m["q_cut"] / m["q_ref"] - 1.0, m["q_cut"] / q_ritter - 1.0
            vs_ref_long = m["q_cut_long"] / m["q_ref_long"] - 1.0
            per_level.append((m["worst_mean"], abs(vs_ref), abs(vs_ritter), m["closure"], m["worst_mean_long"],
                              abs(vs_ref_long), d / D))
            label = f"{c}, dr = {d}"
            rows.append([c, d, int(cut.summary["n_particles"]), int(cut.summary["n_steps"]), m["worst_mean"], m["worst_max"],
                         m["q_cut"] / q_ritter, m["q_ref"] / q_ritter, vs_ref, m["worst_mean_long"], m["worst_mean_long"] * D / d,
                         vs_ref_long, m["closure"]] + cost_cells(cut))
            samples.append(sample(cut, {"outlet": c, "dr": d}, m["worst_mean"], "free-surface distance / d"))
            tp = t_plus(m["times"], G, D)
            style = "-" if i == len(levels) - 1 else ":"
            ax_d.plot(tp, m["distance_mean"], ls=style, color=f"C{ci}", label=f"{label}")
            out_at_snapshots = np.interp(m["times"], m["t_cut"], m["out_cut"])  # per step it is the particles' count
            ax_q.plot(tp[1:], np.gradient(out_at_snapshots, m["times"])[1:] / q_ritter, lw=1.0, ls=style,
                      color=f"C{ci}", label=f"cut, {label}")
            if ci == 0:
                ax_q.plot(tp[1:], -np.gradient(m["ref_volume"], m["times"])[1:] / q_ritter, lw=1.2, ls=style, color="k",
                          label=f"non-cut at x = 0, dr = {d}")
            if i == len(levels) - 1:
                edges, a, b = m["surfaces"]
                centres = 0.5 * (edges[1:] + edges[:-1])
                for k, target in enumerate((0.5, 1.0, 2.0, 4.0)):
                    j = int(np.argmin(np.abs(tp - target)))
                    ax_s.plot(centres, surface_height(a[j][1], edges, d) / D, color=f"C{ci}", lw=0.8,
                              label=f"cut, {c}" if k == 0 else None)
                    if ci == 0:
                        xb = b[j][1]
                        ax_s.plot(centres, surface_height(xb[xb[:, 0] >= 0], edges, d) / D, color="k", ls="--", lw=0.8,
                                  label="non-cut, t+ = 0.5, 1, 2, 4" if k == 0 else None)
        for quantity, values in zip(measured, zip(*per_level)):
            measured[quantity][c] = Ladder(levels, values)
    ax_s.axhline(4.0 / 9.0, color="k", lw=0.6, ls=":", label="Ritter's dam-site depth 4d/9")
    ax_s.set_xlabel("x / d")
    ax_s.set_ylabel("free surface h / d")
    ax_s.legend(fontsize=7)
    ax_d.axvline(until, color="k", lw=0.6)
    ax_d.axvline(until_long, color="k", lw=0.6, ls="--")
    ax_d.set_xlabel("t+ = t sqrt(g / d)")
    ax_d.set_ylabel("mean |h_cut - h_noncut| / d over 0 < x < d")
    ax_d.legend(fontsize=7)
    ax_q.axhline(1.0, color="k", lw=0.8, ls="-.", label="Ritter (8/27) sqrt(g) d^1.5")
    for t in (window["discharge_from"], float(t_plus(ritter_dam_site_end(D, G), G, D))):
        ax_q.axvline(t, color="k", lw=0.6, ls=":")
    ax_q.set_ylim(0.0, 2.0)
    ax_q.set_xlabel("t+")
    ax_q.set_ylabel("discharge through the dam site / Ritter's")
    ax_q.legend(fontsize=6)
    fig.tight_layout()
    fig_path = ctx.figure_dir / "cut_dam_break.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    t_end = float(t_plus(ritter_dam_site_end(D, G), G, D))
    table = Table(f"levels (distances: worst over t+ <= {until:g}; discharges: mean over {window['discharge_from']:g} <= t+ <= "
                  f"{t_end:.2f}, where Ritter holds at the dam site)",
                  ["outlet", "dr", "particles", "steps", "worst mean distance / d", "worst max distance / d", "Q_cut / Q_Ritter",
                   "Q_noncut / Q_Ritter", "Q_cut / Q_noncut - 1", f"worst mean distance / d, t+ <= {until_long:g}",
                   "the same / dr", f"Q_cut / Q_noncut - 1, {window['discharge_from']:g} <= t+ <= {until_long:g}",
                   "ledger closure"] + COST_COLUMNS, rows)
    runs = ref_runs + [r for rs in cut_runs.values() for r in rs]
    return CaseResult(name, case.kind, case.claim, [],
                      [Figure("free surfaces (cut in colour, non-cut dashed), their distance, dam-site discharge", fig_path)],
                      [table], total_cost(runs), samples, measured=measured)
