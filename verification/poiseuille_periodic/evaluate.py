"""Evaluation of the periodic Poiseuille case: relative L2 error of the steady velocity profile and
the transverse velocity over a resolution ladder, from the last snapshot; case.toml judges them."""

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


def last_snapshot(folder):
    files = sorted((folder / "snapshots").glob("snap_*.h5"))
    with h5py.File(files[-1], "r") as f:
        return f["position"][:, :2], f["velocity"][:, :2], f["kind"][:]


def evaluate(case, ctx) -> CaseResult:
    dr, runs, failure = run_ladder(case, ctx)
    if failure:
        return failure
    scene = resolved(runs[0])
    g_x, nu = scene["fluid_properties"]["gravity"][0], scene["fluid_properties"]["nu"]
    width = boundary(scene, "top")[0][1] - boundary(scene, "bottom")[0][1]

    def exact(y):
        return g_x / (2.0 * nu) * y * (width - y)

    errors, transverse = [], []
    fig, (ax_profile, ax_error) = plt.subplots(1, 2, figsize=(10, 4))
    for d, r in zip(dr, runs):
        x, v, kind = last_snapshot(r.folder)
        free = kind == 0
        y, u = x[free, 1], v[free]
        ref = exact(y)
        errors.append(float(np.sqrt(np.sum((u[:, 0] - ref) ** 2) / np.sum(ref**2))))
        transverse.append(float(np.max(np.abs(u[:, 1])) / exact(0.5 * width)))
        ax_profile.plot(u[:, 0], y, ".", ms=2, label=f"dr = {d}")
    yy = np.linspace(0, width, 101)
    ax_profile.plot(exact(yy), yy, "k-", lw=1, label="analytic")
    ax_profile.set_xlabel("u_x (m/s)")
    ax_profile.set_ylabel("y (m)")
    ax_profile.legend(fontsize=8)
    convergence(ax_error, dr, errors, "relative L2 error", slope=1.0)
    ax_error.set_xlabel("dr")
    fig.tight_layout()
    fig_path = ctx.figure_dir / "poiseuille_profile.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    measured = {"velocity profile": Ladder(dr, errors), "transverse velocity / u_max": Ladder(dr, transverse)}
    return ladder_result(case, dr, runs, measured, [Figure("steady profile and error ladder", fig_path)], "velocity profile")
