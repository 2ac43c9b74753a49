"""Evaluation of the differentially heated cavity against de Vahl Davis (1983): the mean Nusselt number,
the heat carried through the hot and the cold half, and the mid-line velocity maxima with their
positions, from the free particles of the last snapshot of each run (README.md gives the formulas),
per Ra and dr; case.toml judges them. alpha, the wall temperatures and L come from each run's
resolved scene; the bench mark from reference_data/devahldavis_1983_cavity.csv."""

from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import reference_path, require_keys  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import boundary, resolved  # noqa: E402

TABLES = {"rayleigh"}
RAYLEIGH_KEYS = {"ra", "set", "dr", "why"}
STEADY_WINDOW = 0.1  # the last 10 % of the run
FIT_HALF_WIDTH = 2.5  # the maxima: a quadratic through the particles within this many dr of the largest


def read_benchmark(path):
    """{(Ra, quantity): (value, position or None)} of the reference file."""
    rows = list(csv.DictReader(line for line in path.read_text().splitlines() if not line.startswith("#")))
    return {(int(r["Ra"]), r["quantity"]): (float(r["value"]), float(r["position"]) if r["position"] else None) for r in rows}


def snapshots(folder):
    return sorted((folder / "snapshots").glob("snap_*.h5"))


def free_particles(path):
    """time, positions, velocities, temperatures and volumes of the free particles of one snapshot."""
    with h5py.File(path, "r") as f:
        free = f["kind"][:] == 0
        return (float(f.attrs["time"]), f["position"][:, :2][free], f["velocity"][:, :2][free],
                f["temperature"][:][free], f["volume"][:][free])


def nusselt(x, v, t, vol, geometry):
    """(mean, hot half, cold half) Nusselt numbers. Q(x) = int (u T - alpha dT/dx) dy is the same on
    every vertical line at steady state; over [0, a] it integrates to sum_{x<a} V u (T - T_0) +
    alpha int (T_h - T(a, y)) dy, over [a, L] to sum_{x>a} V u (T - T_0) + alpha int (T(a, y) - T_c) dy,
    with a = L/2 and int T(a, y) dy = L times the volume-weighted mean of T over the particles
    within dr of x = a; over [0, L] to sum V u (T - T_0) + alpha dT L."""
    alpha, t_hot, t_cold, length, dr = geometry
    dt = t_hot - t_cold
    flux = vol * v[:, 0] * (t - 0.5 * (t_hot + t_cold))
    a = 0.5 * length
    strip = np.abs(x[:, 0] - a) < dr
    mid = np.sum(vol[strip] * t[strip]) / np.sum(vol[strip]) * length
    hot = (np.sum(flux[x[:, 0] < a]) + alpha * (t_hot * length - mid)) / (a * alpha * dt)
    cold = (np.sum(flux[x[:, 0] >= a]) + alpha * (mid - t_cold * length)) / ((length - a) * alpha * dt)
    mean = np.sum(flux) / (alpha * dt * length) + 1.0
    return float(mean), float(hot), float(cold)


def line_maximum(along, across, value, dr):
    """The largest value on a mid-line and where: value ~ c0 + c1 s + c2 s^2 + c3 n over the particles
    within FIT_HALF_WIDTH dr (along) of the largest one, s along the line, n across it."""
    k = int(np.argmax(value))
    near = np.abs(along - along[k]) < FIT_HALF_WIDTH * dr
    s, n = along[near] - along[k], across[near]
    c = np.linalg.lstsq(np.column_stack([np.ones_like(s), s, s**2, n]), value[near], rcond=None)[0]
    if c[2] >= 0.0 or len(s) < 6:
        return float(value[k]), float(along[k])
    s_max = float(np.clip(-c[1] / (2.0 * c[2]), s.min(), s.max()))
    return float(c[0] + c[1] * s_max + c[2] * s_max**2), float(along[k] + s_max)


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    bench = read_benchmark(reference_path(case.folder, case.data["case"]["references"][0], str(path)))
    series = case.data["rayleigh"]
    for i, s in enumerate(series):
        require_keys(s, RAYLEIGH_KEYS, f"{path} [[rayleigh]] {i}", required={"ra", "set", "dr"})
    requests = [(s, d) for s in series for d in s["dr"][ctx.tier]]
    runs = ctx.runner.run_all([RunRequest("run", case.scenes[0], tuple(s["set"]) + (f"numerics.dr={d!r}",)) for s, d in requests])
    bad = [r for r in runs if not r.ok]
    if bad:
        return CaseResult(case.name, case.kind, case.claim, [failed(case.name, "runs", bad[0].cause)])
    quantities = ("Nu error", "u_max error", "v_max error", "u_max position error", "v_max position error",
                  "hot-cold difference", "Nusselt change", "dr / L")
    values = {q: {f"Ra = {s['ra']}": ([], []) for s in series} for q in quantities}
    rows = []
    fig, (ax_nu, ax_u, ax_v) = plt.subplots(1, 3, figsize=(15, 4.5))
    for (s, d), r in zip(requests, runs):
        ra = int(s["ra"])
        scene = resolved(r)
        alpha = float(scene["temperature"]["diffusivity"])
        walls = {b["name"]: b for b in scene["boundary"]}
        length = boundary(scene, "cold")[0][0] - boundary(scene, "hot")[0][0]
        geometry = (alpha, float(walls["hot"]["temperature"]), float(walls["cold"]["temperature"]), length, d)
        files = snapshots(r.folder)
        history = []
        for f in files:
            time, x, v, t, vol = free_particles(f)
            history.append((time, nusselt(x, v, t, vol, geometry)[0]))
        times, nus = np.array(history).T
        nu_before = np.interp(times[-1] * (1.0 - STEADY_WINDOW), times, nus)
        _, x, v, t, vol = free_particles(files[-1])
        nu, nu_hot, nu_cold = nusselt(x, v, t, vol, geometry)
        scale = alpha / length  # velocities in alpha / L
        vertical = np.abs(x[:, 0] - 0.5 * length) < d
        horizontal = np.abs(x[:, 1] - 0.5 * length) < d
        u_max, y_max = line_maximum(x[vertical, 1], x[vertical, 0] - 0.5 * length, v[vertical, 0] / scale, d)
        v_max, x_max = line_maximum(x[horizontal, 0], x[horizontal, 1] - 0.5 * length, v[horizontal, 1] / scale, d)
        nu_ref = bench[(ra, "Nu_mean")][0]
        u_ref, y_ref = bench[(ra, "u_max")]
        v_ref, x_ref = bench[(ra, "v_max")]
        measured = {"Nu error": abs(nu - nu_ref) / nu_ref,
                    "u_max error": abs(u_max - u_ref) / u_ref,
                    "v_max error": abs(v_max - v_ref) / v_ref,
                    "u_max position error": abs(y_max / length - y_ref),
                    "v_max position error": abs(x_max / length - x_ref),
                    "hot-cold difference": abs(nu_hot - nu_cold) / nu,
                    "Nusselt change": abs(nus[-1] - nu_before) / abs(nus[-1]),
                    "dr / L": d / length}
        label = f"Ra = {s['ra']}"
        for q, value in measured.items():
            values[q][label][0].append(d)
            values[q][label][1].append(value)
        rows.append([ra, d, int(r.summary["n_particles"]), int(r.summary["n_steps"]),
                     f"{nu:.4f} ({nu_ref})", f"{nu_hot:.4f} / {nu_cold:.4f}",
                     f"{u_max:.3f} at {y_max / length:.3f} ({u_ref} at {y_ref})",
                     f"{v_max:.3f} at {x_max / length:.3f} ({v_ref} at {x_ref})",
                     f"{measured['Nusselt change']:.1e}"] + cost_cells(r))
        line = ax_nu.plot(times, nus, "-", lw=1.2, label=f"Ra = {ra}, dr = {d}")[0]
        ax_nu.axhline(nu_ref, color=line.get_color(), ls=":", lw=0.8)
        order = np.argsort(x[vertical, 1])
        ax_u.plot(v[vertical, 0][order] / scale, x[vertical, 1][order] / length, ".", ms=2, color=line.get_color(),
                  label=f"Ra = {ra}, dr = {d}")
        ax_u.plot([u_ref], [y_ref], "k+", ms=9)
        ax_v.plot(x[horizontal, 0] / length, v[horizontal, 1] / scale, ".", ms=2, color=line.get_color(),
                  label=f"Ra = {ra}, dr = {d}")
        ax_v.plot([x_ref], [v_ref], "k+", ms=9)
    ax_nu.set(xlabel="t alpha / L^2", ylabel="mean Nu (particles)", title="Nu (dotted: de Vahl Davis)")
    ax_u.set(xlabel="u L / alpha within dr of x = L/2", ylabel="y / L", title="+: bench mark maxima")
    ax_v.set(xlabel="x / L", ylabel="v L / alpha within dr of y = L/2")
    for ax in (ax_nu, ax_u, ax_v):
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig_path = ctx.figure_dir / "natural_convection_cavity.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    measured_ladders = {q: {label: Ladder(*pair) for label, pair in by_label.items()} for q, by_label in values.items()}
    table = Table("runs", ["Ra", "dr", "particles", "steps", "Nu (dVD)", "Nu hot / cold half", "u_max (dVD)",
                           "v_max (dVD)", "Nu change (last 10 %)"] + COST_COLUMNS, rows)
    return CaseResult(case.name, case.kind, case.claim, [],
                      [Figure("Nusselt number in time and the mid-line velocities against de Vahl Davis (1983)", fig_path)],
                      [table], total_cost(runs), [], measured=measured_ladders)
