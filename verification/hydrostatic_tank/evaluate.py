"""Evaluation of the hydrostatic tank: pressure against rho g (d - z) at the end and the spurious
velocity over the run, over a resolution ladder; case.toml judges them."""

from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.ladder import ladder_result, run_ladder  # noqa: E402
from sluice_vv.plots import convergence  # noqa: E402
from sluice_vv.report import CaseResult, Figure  # noqa: E402
from sluice_vv.scene import resolved  # noqa: E402

TABLES = {"ladder"}
LATE = 1.0  # s: the spurious speed is judged over the last second


def last_snapshot(folder):
    files = sorted((folder / "snapshots").glob("snap_*.h5"))
    with h5py.File(files[-1], "r") as f:
        return f["position"][:, :2], f["pressure"][:], f["kind"][:], f["free_surface"][:]


def speed_history(folder):
    with (folder / "diagnostics.csv").open() as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["time"]) for r in rows]), np.array([float(r["max_speed"]) for r in rows])


def evaluate(case, ctx) -> CaseResult:
    dr, runs, failure = run_ladder(case, ctx)
    if failure:
        return failure
    scene = resolved(runs[0])
    rho, g = scene["fluid_properties"]["rho"], -scene["fluid_properties"]["gravity"][1]
    depth = scene["initial"]["hydrostatic_level"]
    wave_speed = np.sqrt(g * depth)
    p_errors, late, whole = [], [], []
    fig, (ax_p, ax_u, ax_e) = plt.subplots(1, 3, figsize=(14, 4))
    for d, r in zip(dr, runs):
        x, p, kind, surface = last_snapshot(r.folder)
        inner = (kind == 0) & (surface == 0)
        exact = rho * g * (depth - x[inner, 1])
        p_errors.append(float(np.sqrt(np.mean((p[inner] - exact) ** 2)) / (rho * g * depth)))
        t, speed = speed_history(r.folder)
        late.append(float(speed[t >= t[-1] - LATE].max() / wave_speed))
        whole.append(float(speed.max() / wave_speed))
        ax_p.plot(p[inner] / (rho * g * depth), x[inner, 1] / depth, ".", ms=2, label=f"dr = {d}")
        ax_u.semilogy(t, speed / wave_speed, lw=1, label=f"dr = {d}")
    zz = np.linspace(0, 1, 11)
    ax_p.plot(1 - zz, zz, "k-", lw=1, label="rho g (d - z)")
    ax_p.set_xlabel("p / (rho g d)")
    ax_p.set_ylabel("z / d")
    ax_p.legend(fontsize=8)
    bound = next(e["bound"] for e in case.data["expect"] if e["quantity"] == "spurious speed, last second")
    ax_u.axhline(bound, color="k", ls="--", lw=1, label="bound (finest, last second)")
    ax_u.set_xlabel("t (s)")
    ax_u.set_ylabel("max |u| / sqrt(g d)")
    ax_u.legend(fontsize=8)
    convergence(ax_e, dr, p_errors, "pressure rel. L2 error", slope=1.0)
    ax_e.set_xlabel("dr (m)")
    fig.tight_layout()
    fig_path = ctx.figure_dir / "hydrostatic_tank.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    measured = {"pressure": Ladder(dr, p_errors), "spurious speed, last second": Ladder(dr, late),
                "spurious speed, whole run": Ladder(dr, whole)}
    return ladder_result(case, dr, runs, measured, [Figure("pressure profile, spurious speed, error ladder", fig_path)],
                         "pressure")
