"""Evaluation of the Couette start-up: relative L2 error of u_x against the series solution at
t = 0.25, 1 and 4 over a resolution ladder, and the transverse velocity; case.toml judges them.

The series: with the plate at y = 0 at rest and the one at y = H sliding at U from t = 0 over fluid
at rest, u = U y / H + w with w(0, t) = w(H, t) = 0, w_t = nu w_yy and w(y, 0) = -U y / H, so
w = sum_n b_n sin(n pi y / H) exp(-n^2 pi^2 nu t / H^2) with
b_n = -(2 / H) int_0^H (U y / H) sin(n pi y / H) dy = 2 U (-1)^n / (n pi).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.ladder import ladder_result, run_ladder  # noqa: E402
from sluice_vv.plots import convergence  # noqa: E402
from sluice_vv.report import CaseResult, Figure  # noqa: E402
from sluice_vv.scene import boundary, resolved  # noqa: E402

TABLES = {"ladder"}
TIMES = (0.25, 1.0, 4.0)
N_TERMS = 2000  # the tail beyond n is below 2 U / (pi n) exp(-n^2 pi^2 nu t / H^2): nothing at t >= 0.25


def series(y, t, U, H, nu, n_terms=N_TERMS):
    """u(y, t) of the impulsively started plate (the module docstring derives it)."""
    y = np.asarray(y, dtype=float)
    n = np.arange(1, n_terms + 1)[:, None]
    modes = (2.0 * U / np.pi) * ((-1.0) ** n / n) * np.sin(n * np.pi * y[None, :] / H) * np.exp(-(n * np.pi / H) ** 2 * nu * t)
    return U * y / H + modes.sum(axis=0)


def snapshots_at(folder, times):
    """{t: (position, velocity, kind)} of the snapshots at the given times (steps land on them)."""
    found = {}
    for path in sorted((folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            t = float(f.attrs["time"])
            for want in times:
                if abs(t - want) < 1e-9 * max(1.0, want):
                    found[want] = (f["position"][:, :2], f["velocity"][:, :2], f["kind"][:])
    missing = [t for t in times if t not in found]
    if missing:
        raise RuntimeError(f"{folder}: no snapshot at t = {missing}")
    return found


def all_transverse(folder):
    worst = 0.0
    for path in sorted((folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            free = f["kind"][:] == 0
            worst = max(worst, float(np.max(np.abs(f["velocity"][:, 1][free]))))
    return worst


def label(t):
    return f"error at t = {t:g}"


def evaluate(case, ctx) -> CaseResult:
    dr, runs, failure = run_ladder(case, ctx)
    if failure:
        return failure
    scene = resolved(runs[0])
    nu = scene["fluid_properties"]["nu"]
    top = next(b for b in scene["boundary"] if b["name"] == "top")
    U = float(top["velocity"][0])
    H = boundary(scene, "top")[0][1] - boundary(scene, "bottom")[0][1]

    errors = {t: [] for t in TIMES}
    transverse = []
    fig, (ax_profile, ax_error) = plt.subplots(1, 2, figsize=(10, 4))
    yy = np.linspace(0.0, H, 201)
    for t in TIMES:
        ax_profile.plot(series(yy, t, U, H, nu), yy, "k-", lw=1)
    for i, (d, r) in enumerate(zip(dr, runs)):
        snaps = snapshots_at(r.folder, TIMES)
        for t in TIMES:
            x, v, kind = snaps[t]
            free = kind == 0
            y, u = x[free, 1], v[free, 0]
            ref = series(y, t, U, H, nu)
            errors[t].append(float(np.sqrt(np.sum((u - ref) ** 2) / np.sum(ref**2))))
            if i == len(dr) - 1:
                ax_profile.plot(u, y, ".", ms=2, label=f"t = {t:g}, dr = {d}")
        transverse.append(all_transverse(r.folder) / U)
    ax_profile.set_xlabel("u_x (m/s)")
    ax_profile.set_ylabel("y (m)")
    ax_profile.set_title("finest level against the series (lines)")
    ax_profile.legend(fontsize=8)
    for t in (TIMES[0], TIMES[2]):
        ax_error.loglog(dr, errors[t], "s:", label=f"t = {t:g}")
    convergence(ax_error, dr, errors[TIMES[1]], "relative L2 error, t = 1", slope=1.0)
    ax_error.set_xlabel("dr")
    fig.tight_layout()
    fig_path = ctx.figure_dir / "couette_startup.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    measured = {label(t): Ladder(dr, errors[t]) for t in TIMES}
    measured["transverse velocity / U"] = Ladder(dr, transverse)
    return ladder_result(case, dr, runs, measured, [Figure("start-up profiles and error ladders", fig_path)], label(1.0))
