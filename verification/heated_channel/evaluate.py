"""Evaluation of the heated channel: the fully developed temperature profile and the Nusselt number of
the heated plate against the closed form (README.md), from the last snapshot, over a resolution
ladder; case.toml judges them. q, kappa, W come from each run's resolved scene."""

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
NUSSELT = 70.0 / 13.0  # one plate at constant flux, the other adiabatic (README.md)


def theta_exact(y, q, kappa, width):
    """theta(y) - theta(0) of the fully developed profile, heated plate at y = 0."""
    eta = np.asarray(y) / width
    return q * width / kappa * (eta**3 - eta**4 / 2.0 - eta)


def bulk(theta_poly, u_poly, width):
    """int u theta dy / int u dy over [0, W] of two polynomials."""
    num = np.polynomial.polynomial.Polynomial(np.polynomial.polynomial.polymul(theta_poly.coef, u_poly.coef)).integ()
    den = u_poly.integ()
    return (num(width) - num(0.0)) / (den(width) - den(0.0))


def last_snapshot(folder):
    files = sorted((folder / "snapshots").glob("snap_*.h5"))
    with h5py.File(files[-1], "r") as f:
        return f["position"][:, :2], f["velocity"][:, :2], f["temperature"][:], f["kind"][:]


def evaluate(case, ctx) -> CaseResult:
    dr, runs, failure = run_ladder(case, ctx)
    if failure:
        return failure
    scene = resolved(runs[0])
    kappa = scene["temperature"]["diffusivity"]
    q = next(b for b in scene["boundary"] if b["name"] == "heated")["heat_flux"]
    width = boundary(scene, "adiabatic")[0][1] - boundary(scene, "heated")[0][1]
    P = np.polynomial.polynomial.Polynomial
    u_exact = P([0.0, width, -1.0])  # shape of u: only its shape enters T_b
    scale = q * width / kappa
    theta_poly = P([0.0, -scale / width, 0.0, scale / width**3, -scale / (2.0 * width**4)])  # theta_exact in y
    theta_b_exact = bulk(theta_poly, u_exact, width)
    if abs(theta_b_exact + 13.0 / 35.0 * scale) > 1e-12 * scale:  # the closed form of README.md
        raise ValueError(f"theta_b = {theta_b_exact} is not -(13/35) q W / kappa = {-13.0 / 35.0 * scale}")
    errors, nusselt = [], []
    fig, (ax_profile, ax_error) = plt.subplots(1, 2, figsize=(10, 4))
    for d, r in zip(dr, runs):
        x, v, temperature, kind = last_snapshot(r.folder)
        free = kind == 0
        y, t, u = x[free, 1], temperature[free], v[free, 0]
        t_fit = P.fit(y, t, 4).convert()  # holds the exact quartic
        u_fit = P.fit(y, u, 2).convert()
        t_b = bulk(t_fit, u_fit, width)
        nusselt.append(float(q * 2.0 * width / (kappa * (t_fit(0.0) - t_b))))
        measured_excess = t - t_b
        exact_excess = theta_exact(y, q, kappa, width) - theta_b_exact
        errors.append(float(np.sqrt(np.sum((measured_excess - exact_excess) ** 2) / np.sum(exact_excess**2))))
        ax_profile.plot(measured_excess, y, ".", ms=2, label=f"dr = {d}")
    yy = np.linspace(0.0, width, 101)
    ax_profile.plot(theta_exact(yy, q, kappa, width) - theta_b_exact, yy, "k-", lw=1, label="closed form")
    ax_profile.set_xlabel("T - T_b (K)")
    ax_profile.set_ylabel("y (m)")
    ax_profile.legend(fontsize=8)
    convergence(ax_error, dr, errors, "relative L2 error of T - T_b", slope=1.0)
    ax_error.set_xlabel("dr")
    fig.tight_layout()
    fig_path = ctx.figure_dir / "heated_channel.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    measured = {"temperature profile": Ladder(dr, errors), "Nusselt number": Ladder(dr, nusselt)}
    figures = [Figure(f"fully developed T - T_b at t = end (closed form: line; Nu = 70/13 = {NUSSELT:.4f})", fig_path)]
    return ladder_result(case, dr, runs, measured, figures, "temperature profile")
