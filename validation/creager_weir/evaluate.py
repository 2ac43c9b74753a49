"""Evaluation of the Creager (WES) weir (seed paper section 7.3): the steady head H upstream against
the head that the experimental discharge coefficient gives for the imposed discharge, the crest
pressure (its sign at the apex, where it turns positive again) against EM 1110-2-1603, the discharge
through three sections, the mass ledger and the steadiness of the averaging window; k-epsilon and
the same scene laminar, over a resolution ladder."""

from __future__ import annotations

import csv
import importlib.util
import math
from pathlib import Path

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

TABLES = {"ladder", "weir", "heads", "models", "viscosity", "window"}
LADDER_KEYS = {"dr", "h_over_dr", "levels"}
WEIR_KEYS = {"Hd", "Hp", "gauge_x", "why_gauge_x", "apex_half_width", "crest_to", "sections_x", "why_sections_x"}
HEAD_KEYS = {"names", "scenes", "tiers"}
MODEL_KEYS = {"names", "scenes", "tiers"}
VISCOSITY_KEYS = {"nu", "why"}
WINDOW_KEYS = {"end", "average", "why"}
SECTIONS = ("upstream", "crest", "apron")
ROOT = Path(__file__).resolve().parents[2]


def reference_rows(name):
    """The rows of a reference CSV (its '#' header skipped) as dicts."""
    with (ROOT / "reference_data" / name).open() as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def cq_head(q, g, hd):
    """H with q = Cq(H / Hd) sqrt(2 g H^3), Cq the experimental table (linear in H / Hd): eq. (36)
    solved by fixed-point iteration (Cq varies slowly: converges in a few steps)."""
    rows = reference_rows("spillway_wes_discharge_coefficient.csv")
    x = np.array([float(r["H_over_Hd"]) for r in rows])
    cq = np.array([float(r["m_equals_Cq"]) for r in rows])
    h = hd
    for _ in range(100):
        nxt = (q / (np.interp(h / hd, x, cq) * math.sqrt(2.0 * g))) ** (2.0 / 3.0)
        if abs(nxt - h) < 1e-12:
            break
        h = nxt
    return float(h), float(np.interp(h / hd, x, cq))


def em_return_range(h_over_hd):
    """The EM 1110-2-1603 range of x/Hd where the crest pressure returns to positive, or None."""
    for r in reference_rows("spillway_crest_pressure_facts_EM1110-2-1603.csv"):
        if abs(float(r["He_over_Hd"]) - h_over_hd) < 1e-9:
            return float(r["X_over_Hd_pressure_returns_positive_min"]), float(r["X_over_Hd_pressure_returns_positive_max"])
    return None


def read_csv(path):
    with path.open() as f:
        return list(csv.DictReader(f))


def measure(run, weir, window, g, hd, hp):
    """What one run gives: the head at the gauge over time and its window mean, the three sections'
    mean discharge, the time-mean wall pressure along the crest, the mean free surface, the ledger."""
    scene = resolved(run)
    inlet = next(b for b in scene["boundary"] if b.get("kind") == "velocity")
    speed = inlet["speed"]
    u_mean = float(speed[-1][1]) if isinstance(speed, list) else float(speed)
    q = u_mean * float(inlet["depth"])
    rho = float(scene["fluid_properties"]["rho"])
    t_end = float(scene["time"]["end"])
    t_from = t_end - window["average"]
    eta_rows = read_csv(run.folder / "probes" / "eta.csv")
    times = np.array(sorted({float(r["time"]) for r in eta_rows}))
    xs = np.array(sorted({float(r["x"]) for r in eta_rows}))
    eta = np.full((len(times), len(xs)), np.nan)
    ti = {t: i for i, t in enumerate(times)}
    xi = {x: i for i, x in enumerate(xs)}
    for r in eta_rows:
        eta[ti[float(r["time"])], xi[float(r["x"])]] = float(r["elevation"])
    j = int(np.argmin(np.abs(xs - weir["gauge_x"])))
    depth = eta[:, j]
    head = depth - hp + (q / depth) ** 2 / (2.0 * g)  # eq. (35), the total head above the crest
    in_window = times >= t_from - 1e-9
    h_mean = float(np.nanmean(head[in_window]))
    slope = np.polyfit(times[in_window], head[in_window], 1)[0] if np.count_nonzero(in_window) > 2 else math.nan
    ledger = read_csv(run.folder / "mass_ledger.csv")
    closure = max(abs(float(r["closure"])) for r in ledger) / float(ledger[0]["initial_mass"])
    # the discharge through the sections x_s: sum of V_a u_a over the free particles within dr of
    # x_s, over 2 dr (a section probe's Shepard velocity reaches a kernel support above the free
    # surface and read 4 q on the thin apron flow); the time-mean wall pressure along the weir (the
    # top of the upstream face to the toe), per vertex
    dr = float(scene["numerics"]["dr"])
    x_sections = dict(zip(SECTIONS, weir["sections_x"]))
    flux = {s: [] for s in SECTIONS}
    pressure, count = {}, 0
    for path in sorted((run.folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            if float(f.attrs["time"]) < t_from - 1e-9:
                continue
            pos, kind, p = f["position"][:, :2], f["kind"][:], f["pressure"][:]
            u = f["velocity"][:, 0]
        for label, x_s in x_sections.items():
            near = (kind == 0) & (np.abs(pos[:, 0] - x_s) < dr)
            flux[label].append(dr * dr * float(np.sum(u[near])) / (2.0 * dr))
        on = (kind == 1) & (pos[:, 0] >= -0.29 * hd) & (pos[:, 0] <= weir["crest_to"] * hd) & (pos[:, 1] > 0.5 * hp) & (pos[:, 1] <= hp + 1e-9)
        for (x, y), value in zip(pos[on], p[on]):
            key = (round(float(x), 6), round(float(y), 6))
            pressure[key] = pressure.get(key, 0.0) + float(value)
        count += 1
    sections = {label: float(np.mean(v)) if v else math.nan for label, v in flux.items()}
    keys = sorted(pressure)
    x_crest = np.array([k[0] for k in keys]) / hd
    p_crest = np.array([pressure[k] / max(count, 1) for k in keys]) / (rho * g * h_mean)
    apex = np.abs(x_crest) <= weir["apex_half_width"]
    # where the pressure turns positive again: the first crossing from < 0 to >= 0 downstream of the
    # crest's minimum (NaN where it is nowhere negative)
    x_return = math.nan
    if len(p_crest) and np.min(p_crest) < 0.0:
        i = int(np.argmin(p_crest))
        for k in range(i, len(p_crest) - 1):
            if p_crest[k] < 0.0 <= p_crest[k + 1]:
                x_return = float(x_crest[k] + (x_crest[k + 1] - x_crest[k]) * (-p_crest[k]) / (p_crest[k + 1] - p_crest[k]))
                break
    on_crest = (x_crest >= -0.2818 - 1e-6) & (x_crest <= 1.0)
    return {
        "q": q, "times": times, "head": head, "h_mean": h_mean, "drift": abs(slope) * window["average"] / h_mean,
        "sections": sections, "closure": closure, "x_crest": x_crest, "p_crest": p_crest,
        "apex": float(np.mean(p_crest[apex])) if np.any(apex) else math.nan,
        "min_crest": float(np.min(p_crest[on_crest])) if np.any(on_crest) else math.nan,
        "x_return": x_return, "xs": xs, "surface": np.array([np.nanmean(c) if np.any(np.isfinite(c)) else np.nan for c in eta[in_window].T]), "snapshots": count,
    }


def stale_scenes(folder):
    """The scene files that differ from what make_scenes.py writes from the reference data."""
    spec = importlib.util.spec_from_file_location("creager_make_scenes", folder / "make_scenes.py")
    make = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make)
    stale = []
    for tag, c in make.CASES.items():
        for turbulent, suffix in ((True, ""), (False, "_laminar")):
            path = folder / f"weir_{tag}{suffix}.toml"
            if not path.exists() or path.read_text() != make.scene(tag, c, turbulent):
                stale.append(path.name)
    return stale


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    for table, keys in (("ladder", LADDER_KEYS), ("weir", WEIR_KEYS), ("heads", HEAD_KEYS), ("models", MODEL_KEYS),
                        ("viscosity", VISCOSITY_KEYS), ("window", WINDOW_KEYS)):
        require_keys(case.data[table], keys, f"{path} [{table}]", required=keys)
    ladder, weir, heads, models = case.data["ladder"], case.data["weir"], case.data["heads"], case.data["models"]
    window = case.data["window"]
    name = case.name
    stale = stale_scenes(case.folder)
    if stale:
        return CaseResult(name, case.kind, case.claim, [failed(name, "scenes", f"{', '.join(stale)}: not what make_scenes.py "
                                                                          "writes from the reference data (run it)")])
    hd, hp = float(weir["Hd"]), float(weir["Hp"])
    levels = ladder["dr"][: ladder["levels"][ctx.tier]]
    chosen = heads["tiers"][ctx.tier]
    settings = lambda d: (f"numerics.dr={d}", f"numerics.h_over_dr={ladder['h_over_dr']}",  # noqa: E731
                          f"fluid_properties.nu={case.data['viscosity']['nu']}", f"time.end={window['end']}")
    runs = {}
    for h in chosen:
        scene_of = dict(zip(heads["names"], heads["scenes"]))[h]
        for m, suffix in zip(models["names"], models["scenes"]):
            if m not in models["tiers"][ctx.tier]:
                continue
            scene = case.folder / scene_of.replace(".toml", f"{suffix}.toml")
            runs[(h, m)] = ctx.runner.run_all([RunRequest("run", scene, settings(d)) for d in levels])
    every = [r for rs in runs.values() for r in rs]
    bad = [r for r in every if not r.ok]
    if bad:
        return CaseResult(name, case.kind, case.claim, [failed(name, "runs", f"{bad[0].folder}: {bad[0].cause}")])
    g = -float(resolved(every[0])["fluid_properties"]["gravity"][1])
    quantities = ("H / H_Cq - 1", "H drift over the window / H", "apex pressure / (rho g H)",
                  "min crest pressure / (rho g H), -0.28 <= x/Hd <= 1", "x/Hd where the crest pressure turns positive",
                  "mass ledger closure") + tuple(f"|Q_{s} / q - 1|" for s in SECTIONS)
    measured = {qn: {} for qn in quantities}
    rows = []
    fig, (ax_s, ax_p, ax_h) = plt.subplots(1, 3, figsize=(17, 4.8))
    crest = reference_rows("spillway_wes_crest_profile_points.csv")
    cx = np.array([float(r["x_over_Hd"]) for r in crest]) * hd
    cy = hp - np.array([float(r["y_over_Hd"]) for r in crest]) * hd
    ax_s.plot(cx[cy >= 0], cy[cy >= 0], color="0.3", lw=1.5, label="WES crest (reference_data)")
    for ci, ((h, m), rs) in enumerate(runs.items()):
        label = f"H/Hd = {h}, {m}"
        per_level = []
        for i, (d, run) in enumerate(zip(levels, rs)):
            r = measure(run, weir, window, g, hd, hp)
            h_cq, cq = cq_head(r["q"], g, hd)
            sec = [abs(r["sections"][s] / r["q"] - 1.0) for s in SECTIONS]
            per_level.append((r["h_mean"] / h_cq - 1.0, r["drift"], r["apex"], r["min_crest"], r["x_return"], r["closure"], *sec))
            rows.append([h, m, d, int(run.summary["n_particles"]), int(run.summary["n_steps"]), r["q"], h_cq, cq, r["h_mean"],
                         r["h_mean"] / h_cq - 1.0, r["drift"]] + [r["sections"][s] / r["q"] for s in SECTIONS] +
                        [r["apex"], r["min_crest"], r["x_return"], r["snapshots"], r["closure"]] + cost_cells(run))
            style = "-" if i == len(levels) - 1 else ":"
            ax_s.plot(r["xs"], r["surface"], ls=style, color=f"C{ci}", lw=1.0, label=f"{label}, dr = {d}")
            ax_p.plot(r["x_crest"], r["p_crest"], ls=style, color=f"C{ci}", marker=".", ms=3, lw=0.8, label=f"{label}, dr = {d}")
            ax_h.plot(r["times"], r["head"] / hd, ls=style, color=f"C{ci}", lw=0.8, label=f"{label}, dr = {d}")
            if i == len(levels) - 1:
                ax_h.axhline(h_cq / hd, color=f"C{ci}", lw=0.6, ls="--")
        for qn, values in zip(quantities, zip(*per_level)):
            measured[qn][label] = Ladder(levels, values)
    for h in chosen:
        rng = em_return_range(float(h))
        if rng:
            ax_p.axvspan(*rng, color="0.85", label=f"EM 1110-2-1603: p returns positive, He/Hd = {h}")
    ax_p.axhline(0.0, color="k", lw=0.6)
    ax_s.axvline(weir["gauge_x"], color="k", lw=0.6, ls=":", label="head gauge")
    ax_s.set_xlabel("x (m), crest apex at 0")
    ax_s.set_ylabel("y (m): mean free surface over the window")
    ax_s.legend(fontsize=6)
    ax_p.set_xlabel("x / Hd")
    ax_p.set_ylabel("time-mean wall pressure / (rho g H)")
    ax_p.legend(fontsize=6)
    ax_h.set_xlabel("t (s)")
    ax_h.set_ylabel(f"H / Hd at x = {weir['gauge_x']} m (dashed: from the C_q table)")
    ax_h.axvspan(window["end"] - window["average"], window["end"], color="0.9")
    ax_h.legend(fontsize=6)
    fig.tight_layout()
    fig_path = ctx.figure_dir / "creager_weir.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    table = Table(f"runs (means over the last {window['average']:g} s of {window['end']:g} s; pressures time-mean "
                  "over the window's snapshots)",
                  ["H/Hd", "model", "dr", "particles", "steps", "q (m^2/s)", "H_Cq (m)", "Cq", "H (m)", "H / H_Cq - 1",
                   "H drift / H"] + [f"Q_{s} / q" for s in SECTIONS] +
                  ["apex p / rho g H", "min crest p / rho g H", "x/Hd, p turns positive", "snapshots", "ledger closure"] +
                  COST_COLUMNS, rows)
    return CaseResult(name, case.kind, case.claim, [],
                      [Figure("mean free surface, crest pressure against the EM range, head H against time", fig_path)],
                      [table], total_cost(every), [], measured=measured)
