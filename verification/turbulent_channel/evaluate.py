"""Evaluation of the turbulent channel: the wall's shear velocity against sqrt(F H), the discrete
force balance, u+ against the log law, k and epsilon of the near-wall row against their
equilibrium values, over a resolution ladder at two friction Reynolds numbers; case.toml judges
them."""

from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import require_keys  # noqa: E402
from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import boundary, resolved  # noqa: E402

TABLES = {"ladder", "reynolds"}
WINDOW = 2.0  # s: the last 2 s are judged
KAPPA, C_R, C_MU = 0.41, 5.2, 0.09
LOG_REGION = (30.0, 0.2)  # y+ above, y / H at most
INFORMATION = ("u_star_volume", "k ratio (wall u*)", "epsilon ratio (wall u*)", "log-law error (wall u*)")


def read_rows(path):
    with path.open() as f:
        return list(csv.DictReader(f))


def snapshots(folder, t_from):
    out = []
    for path in sorted((folder / "snapshots").glob("snap_*.h5")):
        with h5py.File(path, "r") as f:
            t = float(f.attrs["time"]) if "time" in f.attrs else None
            if t is None or t < t_from - 1e-9:
                continue
            out.append({k: f[k][()] for k in ("position", "velocity", "kind", "k", "epsilon", "gamma", "volume")})
    return out


def measure(run, nu: float) -> dict:
    scene = resolved(run)
    F = scene["fluid_properties"]["gravity"][0]  # noqa: N806 - the claim's symbols
    y_top = boundary(scene, "top")[0][1]
    H = 0.5 * (y_top - boundary(scene, "bottom")[0][1])  # noqa: N806
    L = scene["periodic"]["x"][1] - scene["periodic"]["x"][0]  # noqa: N806
    dr = scene["numerics"]["dr"]
    u_star = np.sqrt(F * H)
    end = float(run.summary["end_time"])
    rows = read_rows(run.folder / "diagnostics.csv")
    t = np.array([float(r["time"]) for r in rows])
    wall_u = np.array([float(r["wall_u_star"]) for r in rows])
    wall_force = np.array([float(r["wall_force"]) for r in rows])
    window = t >= end - WINDOW
    slope = np.polyfit(t[window], wall_u[window], 1)[0]
    snaps = snapshots(run.folder, end - WINDOW)
    if not snaps:
        raise RuntimeError(f"{run.folder}: no snapshot in the last {WINDOW} s")
    # rows of the lattice by distance to the nearer plate (both halves together)
    y_rows = np.arange(1, int(round(H / dr)) + 1) * dr
    u_rows, k_rows, eps_rows, balance = np.zeros(len(y_rows)), np.zeros(len(y_rows)), np.zeros(len(y_rows)), []
    for s in snaps:
        free = s["kind"] == 0
        y = s["position"][free, 1]
        y = np.minimum(y, y_top - y)
        row = np.rint(y / dr).astype(int) - 1
        for i in range(len(y_rows)):
            sel = row == i
            u_rows[i] += s["velocity"][free, 0][sel].mean() / len(snaps)
            k_rows[i] += s["k"][free][sel].mean() / len(snaps)
            eps_rows[i] += s["epsilon"][free][sel].mean() / len(snaps)
        balance.append(float(np.sum(s["volume"][free] * s["gamma"][free])))
    body = F * np.mean(balance)
    y_plus = y_rows * u_star / nu
    log_law = np.log(y_plus) / KAPPA + C_R
    in_log = (y_plus > LOG_REGION[0]) & (y_rows <= LOG_REGION[1] * H + 1e-9)
    u_plus = u_rows / u_star
    u_wall = float(np.mean(wall_u[window]))
    log_law_wall = np.log(y_rows * u_wall / nu) / KAPPA + C_R
    return {
        "u* / sqrt(F H)": float(np.mean(wall_u[window]) / u_star),
        "discrete force balance": float(abs(np.mean(wall_force[window]) / body - 1.0)),
        "log-law error": float(np.max(np.abs(u_plus[in_log] - log_law[in_log]) / log_law[in_log])),
        "near-wall k ratio": float(k_rows[0] / (u_star**2 / np.sqrt(C_MU))),
        "near-wall epsilon ratio": float(eps_rows[0] / (u_star**3 / (KAPPA * y_rows[0]))),
        "wall u* drift": float(abs(slope) * WINDOW / u_star),
        "y_plus": y_plus, "u_plus": u_plus, "k_plus": k_rows / u_star**2, "t": t, "wall_u": wall_u,
        "u_star_volume": float(np.sqrt(body / (2.0 * L)) / u_star), "first_y_plus": float(y_plus[0]),
        # information: the near-wall ratios and the log law with the wall's own u_* instead of sqrt(F H)
        "k ratio (wall u*)": float(k_rows[0] / (u_wall**2 / np.sqrt(C_MU))),
        "epsilon ratio (wall u*)": float(eps_rows[0] / (u_wall**3 / (KAPPA * y_rows[0]))),
        "log-law error (wall u*)": float(np.max(np.abs(u_rows[in_log] / u_wall - log_law_wall[in_log]) / log_law_wall[in_log])),
    }


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    require_keys(case.data["reynolds"], {"re_tau"}, f"{path} [reynolds]", required={"re_tau"})
    ladder = case.data["ladder"]
    dr = ladder["dr"][: ladder["levels"][ctx.tier]]
    h = ladder["h_over_dr"]
    scene0 = resolved_scene_values(case)
    groups = []
    for re_tau in case.data["reynolds"]["re_tau"]:
        nu = scene0["u_star"] * scene0["H"] / re_tau
        runs = ctx.runner.run_all([RunRequest("run", case.scenes[0], (f"numerics.dr={d}", f"numerics.h_over_dr={h}",
                                                                      f"fluid_properties.nu={nu}")) for d in dr])
        groups.append((f"Re_tau = {re_tau:g}", nu, runs))
    bad = [r for g in groups for r in g[2] if not r.ok]
    if bad:
        return CaseResult(case.name, case.kind, case.claim, [failed(case.name, "runs", bad[0].cause)])
    quantities = ("u* / sqrt(F H)", "discrete force balance", "log-law error", "near-wall k ratio",
                  "near-wall epsilon ratio", "wall u* drift")
    measured = {q: {} for q in quantities}
    rows = []
    fig, (ax_u, ax_k, ax_t) = plt.subplots(1, 3, figsize=(14, 4))
    for label, nu, runs in groups:
        m = [measure(r, nu) for r in runs]
        for q in quantities:
            measured[q][label] = Ladder(dr, [x[q] for x in m])
        for d, r, x in zip(dr, runs, m):
            rows.append([label, d, x["first_y_plus"], int(r.summary["n_particles"]), int(r.summary["n_steps"])]
                        + [x[q] for q in quantities] + [x[q] for q in INFORMATION] + cost_cells(r))
            ax_u.semilogx(x["y_plus"], x["u_plus"], "o", ms=4, label=f"{label}, dr = {d}")
            ax_k.semilogx(x["y_plus"], x["k_plus"], "o", ms=4, label=f"{label}, dr = {d}")
            ax_t.plot(x["t"], x["wall_u"], lw=0.8, label=f"{label}, dr = {d}")
    yp = np.logspace(1, 4, 50)
    ax_u.semilogx(yp, np.log(yp) / KAPPA + C_R, "k-", lw=1, label="log law")
    ax_u.set_xlabel("y+")
    ax_u.set_ylabel("u+ (mean of the last 2 s)")
    ax_u.legend(fontsize=7)
    ax_k.axhline(1.0 / np.sqrt(C_MU), color="k", lw=1, label="1 / sqrt(C_mu)")
    ax_k.set_xlabel("y+")
    ax_k.set_ylabel("k / u_*^2")
    ax_k.legend(fontsize=7)
    ax_t.axhline(1.0, color="k", lw=1)
    ax_t.set_xlabel("t (s)")
    ax_t.set_ylabel("wall u_* (m/s)")
    ax_t.legend(fontsize=7)
    fig.tight_layout()
    fig_path = ctx.figure_dir / "turbulent_channel.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    table = Table("levels (means over the last 2 s; u_* of the volume: sqrt(F sum V gamma / 2 L) / sqrt(F H), what the "
                  "force balance allows; the (wall u*) columns, information only: normalised by the wall's own u_*)",
                  ["case", "dr", "first row y+", "particles", "steps"] + list(quantities) + list(INFORMATION) + COST_COLUMNS,
                  rows)
    runs = [r for g in groups for r in g[2]]
    return CaseResult(case.name, case.kind, case.claim, [],
                      [Figure("u+ and k+ against y+, the wall's u_* in time", fig_path)], [table], total_cost(runs),
                      [], measured=measured)


def resolved_scene_values(case) -> dict:
    """u_* and H of the scene as committed: u_* = sqrt(F H) with F the body force, H the half-height."""
    import tomllib

    with (case.folder / case.scenes[0]).open("rb") as f:
        scene = tomllib.load(f)
    F = scene["fluid_properties"]["gravity"][0]  # noqa: N806
    H = 0.5 * (scene["boundary"][1]["points"][0][1] - scene["boundary"][0]["points"][0][1])  # noqa: N806
    return {"u_star": float(np.sqrt(F * H)), "H": H}
