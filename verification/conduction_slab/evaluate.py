"""Evaluation of the conduction slab: the relative L2 error of T over the free particles against the
Fourier-series transient at kappa t / L^2 = 0.01, 0.05 and 0.2, over a resolution ladder; case.toml
judges them. Constants (kappa, the wall temperatures, L) come from each run's resolved scene."""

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
TIMES = (0.01, 0.05, 0.2)  # kappa t / L^2


def slab_exact(y, t, kappa, length, t0, t1, modes=2000):
    """T(y, t) between walls at T0 (y = 0) and T1 (y = L), T = T0 at t = 0 (Fourier series)."""
    n = np.arange(1, modes + 1)[:, None]
    eta = np.asarray(y)[None, :] / length
    series = np.sum(2.0 * (-1.0) ** n / (n * np.pi) * np.sin(n * np.pi * eta) * np.exp(-(n * np.pi) ** 2 * kappa * t / length**2), axis=0)
    return t0 + (t1 - t0) * (eta[0] + series)


def snapshot_at(folder, t):
    for path in sorted((folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            if abs(float(f.attrs["time"]) - t) <= 1e-9 * max(t, 1.0):
                return f["position"][:, :2], f["velocity"][:, :2], f["temperature"][:], f["kind"][:]
    raise ValueError(f"{folder}: no snapshot at t = {t}")


def evaluate(case, ctx) -> CaseResult:
    dr, runs, failure = run_ladder(case, ctx)
    if failure:
        return failure
    scene = resolved(runs[0])
    kappa = scene["temperature"]["diffusivity"]
    cold = next(b for b in scene["boundary"] if b["name"] == "cold")
    hot = next(b for b in scene["boundary"] if b["name"] == "hot")
    length = boundary(scene, "hot")[0][1] - boundary(scene, "cold")[0][1]
    times = [tau * length**2 / kappa for tau in TIMES]
    errors = {t: [] for t in times}
    speeds = []
    fig, (ax_profile, ax_error) = plt.subplots(1, 2, figsize=(10, 4))
    for d, r in zip(dr, runs):
        speed = 0.0
        for t in times:
            x, v, temperature, kind = snapshot_at(r.folder, t)
            free = kind == 0
            y, temp = x[free, 1], temperature[free]
            ref = slab_exact(y, t, kappa, length, cold["temperature"], hot["temperature"])
            errors[t].append(float(np.sqrt(np.sum((temp - ref) ** 2) / np.sum(ref**2))))
            speed = max(speed, float(np.max(np.linalg.norm(v[free], axis=1))))
            if d == dr[-1]:
                ax_profile.plot(temp, y, ".", ms=2, label=f"t = {t:g}, dr = {d}")
        speeds.append(speed)
    yy = np.linspace(0.0, length, 201)
    for t in times:
        ax_profile.plot(slab_exact(yy, t, kappa, length, cold["temperature"], hot["temperature"]), yy, "k-", lw=0.8)
    ax_profile.set_xlabel("T (K)")
    ax_profile.set_ylabel("y (m)")
    ax_profile.legend(fontsize=7)
    for t in times:
        convergence(ax_error, dr, errors[t], f"t = {t:g}", slope=1.0)
    ax_error.set_xlabel("dr")
    ax_error.legend(fontsize=7)
    fig.tight_layout()
    fig_path = ctx.figure_dir / "conduction_slab.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    worst = [max(errors[t][i] for t in times) for i in range(len(dr))]
    measured = {
        "temperature error": {f"t = {t:g}": Ladder(dr, errors[t]) for t in times},
        "temperature error, worst time": Ladder(dr, worst),
        "speed": Ladder(dr, speeds),
    }
    figures = [Figure("profiles at the finest level (exact: lines) and the error ladders", fig_path)]
    return ladder_result(case, dr, runs, measured, figures, "temperature error, worst time")
