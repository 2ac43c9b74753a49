"""Evaluation of the open Poiseuille channel: the steady pressure slope against -12 mu U / H^2, the
velocity profile, the discharge through internal sections, the particle count and the mass ledger,
over resolution ladders at two Reynolds numbers and for the channel turned by 30 degrees; case.toml
judges them."""

from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import require_keys  # noqa: E402
from sluice_vv.channel_flow import (ChannelFrame, count_drift, count_fluctuation, poiseuille_profile,  # noqa: E402
                                    poiseuille_slope, pressure_slope, profile_error, section_discharge)
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.plots import convergence  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import boundary, resolved  # noqa: E402
from sluice_vv.speed_accuracy import sample  # noqa: E402

TABLES = {"ladder", "reynolds", "inclined"}
SECTIONS = (0.75, 1.5, 2.25)  # s of the discharge sections
PROFILE_RANGE = (1.0, 2.0)  # s range of the particles the profile is judged on


def read_rows(path):
    with path.open() as f:
        return list(csv.DictReader(f))


def steady_window(summary) -> float:
    """The steady state is judged over the second half of the run (3 flow-through times from rest
    to its end at 6 s, two flow-through times of the window)."""
    return 0.5 * float(summary["end_time"])


def length(points) -> float:
    (x0, y0), (x1, y1) = points[0][:2], points[-1][:2]
    return float(np.hypot(x1 - x0, y1 - y0))


def channel(run) -> tuple[float, float, float, float]:
    """rho, the inlet's mean speed U at the end of its ramp, the width H (the inlet) and the length
    L (the bottom wall), from the run's resolved scene."""
    scene = resolved(run)
    inlet = next(b for b in scene["boundary"] if b["name"] == "inlet")
    return (scene["fluid_properties"]["rho"], float(inlet["speed"][-1][1]), length(inlet["points"]),
            length(boundary(scene, "bottom")))


def measure(run, dr: float, nu: float, frame: ChannelFrame) -> dict:
    """Every measured property of one run; see the claim in case.toml."""
    RHO, U, H, L = channel(run)  # noqa: N806 - the claim's symbols
    t0 = steady_window(run.summary)
    # Pressure slope: the least-squares dp/ds of the centreline probe at every step, averaged.
    probe = np.loadtxt(run.folder / "probes" / "centreline.csv", delimiter=",", skiprows=1, ndmin=2)
    times = np.unique(probe[:, 0])
    slopes = [pressure_slope(probe[probe[:, 0] == t, 1], probe[probe[:, 0] == t, 4], -1.0, L) for t in times if t >= t0]
    exact_slope = poiseuille_slope(RHO * nu, U, H)
    mean_p = np.mean([probe[probe[:, 0] == t, 4] for t in times if t >= t0], axis=0)
    s_probe = probe[probe[:, 0] == times[-1], 1] + 0.5  # the probe starts at s = 0.5
    # Profile and discharge from the snapshots of the window.
    profiles, discharges, slices = [], [], []
    for path in sorted((run.folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            if f.attrs["time"] < t0 - 1e-9:
                continue
            free = f["kind"][:] == 0
            s, n = frame.coordinates(f["position"][:][free])
            u_s, _ = frame.components(f["velocity"][:][free])
        middle = (s > PROFILE_RANGE[0]) & (s < PROFILE_RANGE[1])
        profiles.append(profile_error(n[middle], u_s[middle], U, H))
        discharges.append([section_discharge(s, u_s, dr * dr, at, dr) / (U * H) for at in SECTIONS])
        slices = (n[middle], u_s[middle])
    diagnostics = read_rows(run.folder / "diagnostics.csv")
    t = np.array([float(r["time"]) for r in diagnostics])
    count = np.array([float(r["n_particles"]) for r in diagnostics])
    window = t >= t0
    layer = H / dr  # particles in one cross-section layer
    ledger = read_rows(run.folder / "mass_ledger.csv")
    initial_mass = float(ledger[0]["initial_mass"])
    # The channel as a fixed control volume: its area less the wall vertices' half cells (dr / 2
    # along both walls of length L), against the fluid mass at every step of the whole run.
    area = L * H - 2.0 * L * 0.5 * dr
    mass = np.array([float(r["fluid_mass"]) for r in ledger])
    mass_error = mass / (RHO * area) - 1.0
    q = np.mean(discharges, axis=0)
    return {
        "slope": float(np.mean(slopes)), "slope_error": float(np.mean(slopes) / exact_slope - 1.0),
        "slope_steps": len(slopes), "slope_scatter": float(np.std(slopes) / abs(exact_slope)),
        "profile_error": float(np.mean(profiles)),
        "discharge": q.tolist(), "discharge_error": float(np.max(np.abs(q - 1.0))),
        "count_fluctuation": count_fluctuation(count[window]) / layer,
        "count_drift": count_drift(t[window], count[window]) / layer,
        "ledger_closure": max(abs(float(r["closure"])) for r in ledger) / initial_mass,
        "mass_error": float(mass_error[np.argmax(np.abs(mass_error))]),
        "mass_t": np.array([float(r["time"]) for r in ledger]), "mass_series": mass_error,
        "s_probe": s_probe, "mean_p": mean_p, "exact_slope": exact_slope, "profile_sample": slices,
        "t": t, "count": count, "U": U, "H": H, "L": L,
    }


def run_group(ctx, scene, levels, extra):
    return ctx.runner.run_all([RunRequest("run", scene, (f"numerics.dr={d}", f"numerics.h_over_dr={h}") + extra)
                               for d, h in levels])


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    require_keys(case.data["ladder"], {"dr", "h_over_dr", "levels"}, f"{path} [ladder]", required={"dr", "h_over_dr", "levels"})
    require_keys(case.data["reynolds"], {"nu"}, f"{path} [reynolds]", required={"nu"})
    require_keys(case.data["inclined"], {"angle_degrees", "levels"}, f"{path} [inclined]", required={"angle_degrees", "levels"})
    name = case.name
    ladder = case.data["ladder"]
    dr = ladder["dr"][: ladder["levels"][ctx.tier]]
    h = ladder["h_over_dr"]
    viscosities = case.data["reynolds"]["nu"]
    groups = []  # (label suffix, nu, frame, dr list, runs)
    for nu in viscosities:
        groups.append(("", nu, ChannelFrame(), dr,
                       run_group(ctx, case.scenes[0], [(d, h) for d in dr], (f"fluid_properties.nu={nu}",))))
    inclined = case.data["inclined"]
    dr_inclined = ladder["dr"][: inclined["levels"][ctx.tier]]
    nu0 = viscosities[0]
    groups.append((f", inclined {inclined['angle_degrees']:g} deg", nu0,
                   ChannelFrame((0.0, 0.0), inclined["angle_degrees"]), dr_inclined,
                   run_group(ctx, case.scenes[1], [(d, h) for d in dr_inclined], (f"fluid_properties.nu={nu0}",))))
    bad = [r for g in groups for r in g[4] if not r.ok]
    if bad:
        return CaseResult(name, case.kind, case.claim, [failed(name, "runs", bad[0].cause)])

    measured = {q: {} for q in ("pressure slope error", "profile", "discharge error", "particle count fluctuation (layers)",
                                "particle count drift (layers)", "mass ledger closure", "channel mass error", "dr / H")}
    rows, samples = [], []
    fig, axes = plt.subplots(2, 3, figsize=(18, 8))
    ax_p, ax_u, ax_m, ax_n, ax_e, spare = axes.ravel()
    spare.axis("off")
    for suffix, nu, frame, levels, runs in groups:
        m = [measure(r, d, nu, frame) for r, d in zip(runs, levels)]
        finest = m[-1]
        U, H, L = finest["U"], finest["H"], finest["L"]  # noqa: N806 - the claim's symbols
        label = f"Re = {U * H / nu:g}{suffix}"
        for quantity, values in (("pressure slope error", [abs(x["slope_error"]) for x in m]),
                                 ("profile", [x["profile_error"] for x in m]),
                                 ("discharge error", [x["discharge_error"] for x in m]),
                                 ("particle count fluctuation (layers)", [x["count_fluctuation"] for x in m]),
                                 ("particle count drift (layers)", [abs(x["count_drift"]) for x in m]),
                                 ("mass ledger closure", [x["ledger_closure"] for x in m]),
                                 ("channel mass error", [abs(x["mass_error"]) for x in m]),
                                 ("dr / H", [d / x["H"] for d, x in zip(levels, m)])):
            measured[quantity][label] = Ladder(levels, values)
        for d, r, x in zip(levels, runs, m):
            rows.append([label, d, int(r.summary["n_particles"]), int(r.summary["n_steps"]), x["slope"],
                         x["slope_error"], x["slope_scatter"], x["profile_error"], x["discharge_error"],
                         x["count_fluctuation"], x["count_drift"], x["ledger_closure"], x["mass_error"]] + cost_cells(r))
            samples.append(sample(r, {"case": label, "dr": d}, abs(x["slope_error"]), "pressure slope rel. error"))
        ax_p.plot(finest["s_probe"], finest["mean_p"] / abs(finest["exact_slope"] * L), label=f"{label}, dr = {levels[-1]}")
        n, u_s = finest["profile_sample"]
        ax_u.plot(u_s / U, n / H, ".", ms=2, label=f"{label}, dr = {levels[-1]}")
        for d, x in zip(levels, m):
            ax_n.plot(x["t"], (x["count"] - x["count"][-1]) / (H / d), lw=0.8, label=f"{label}, dr = {d}")
            ax_m.plot(x["mass_t"], x["mass_series"] / (d / H), lw=0.8, label=f"{label}, dr = {d}")
        convergence(ax_e, levels, [x["profile_error"] for x in m], f"profile, {label}", slope=1.0)
    s = np.linspace(0.5, 2.5, 11)
    ax_p.plot(s, (L - s) / L, "k--", lw=1, label="-12 mu U / H^2 (outlet p = 0)")
    ax_p.set_xlabel("s (m)")
    ax_p.set_ylabel("mean centreline p / (12 mu U L / H^2)")
    ax_p.legend(fontsize=7)
    nn = np.linspace(0, H, 50)
    ax_u.plot(poiseuille_profile(nn, U, H) / U, nn / H, "k-", lw=1, label="Poiseuille")
    ax_u.set_xlabel("u_s / U (1 < s < 2, last snapshot)")
    ax_u.set_ylabel("n / H")
    ax_u.legend(fontsize=7)
    ax_m.set_xlabel("t (s)")
    ax_m.set_ylabel("(M / (rho A) - 1) / (dr / H)")
    ax_m.axhline(0.1, color="k", ls="--", lw=0.8)
    ax_m.axhline(-0.1, color="k", ls="--", lw=0.8)
    ax_m.legend(fontsize=6)
    ax_n.set_xlabel("t (s)")
    ax_n.set_ylabel("(particles - final) / layer")
    ax_n.legend(fontsize=6)
    ax_e.set_xlabel("dr (m)")
    ax_e.set_ylabel("profile error (RMS / 1.5 U)")
    fig.tight_layout()
    fig_path = ctx.figure_dir / "poiseuille_open.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    table = Table("levels (slope: mean over the steps of the second half; scatter: one step's standard deviation / exact; "
                  "count columns in cross-section layers H / dr)",
                  ["case", "dr", "particles", "steps", "dp/ds (Pa/m)", "slope rel. error", "slope scatter",
                   "profile error", "max discharge error", "count fluctuation", "count drift", "ledger closure",
                   "channel mass error (largest)"]
                  + COST_COLUMNS, rows)
    runs = [r for g in groups for r in g[4]]
    return CaseResult(name, case.kind, case.claim, [],
                      [Figure("mean centreline pressure, profile, channel mass (band dashed), particle count, profile error ladder", fig_path)],
                      [table], total_cost(runs), samples, measured=measured)

