"""Evaluation of the lid-driven cavity against Ghia, Ghia & Shin (1982): u along x = L/2 and v along
y = L/2 from the line probes at the end of each run, at table I's and II's interior points, per Re
and dr; case.toml judges them."""

from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sluice_vv.cases import reference_path, require_keys  # noqa: E402
from sluice_vv.checks import failed  # noqa: E402
from sluice_vv.expect import Ladder  # noqa: E402
from sluice_vv.report import CaseResult, Figure, Table  # noqa: E402
from sluice_vv.runner import COST_COLUMNS, RunRequest, cost_cells, total_cost  # noqa: E402
from sluice_vv.scene import resolved  # noqa: E402

TABLES = {"reynolds"}
REYNOLDS_KEYS = {"re", "set", "dr", "why"}
STEADY_WINDOW = 0.1  # the last 10 % of the run


def read_ghia(path):
    """{(Re, line): (coordinate, value)} of the reference file, wall end points dropped."""
    rows = [r for r in csv.reader(line for line in path.read_text().splitlines() if not line.startswith("#"))]
    out = {}
    for re_, line, c, v in rows[1:]:
        out.setdefault((int(re_), line), []).append((float(c), float(v)))
    return {k: tuple(np.array(a) for a in zip(*[p for p in v if 0.0 < p[0] < 1.0])) for k, v in out.items()}


def last_line(path, along: int):
    """(coordinate along the line, u, v) of the probe file's last time."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    last = data[data["time"] == data["time"][-1]]
    coordinate = last["y"] if along == 1 else last["x"]
    return coordinate, last["u"], last["v"]


def kinetic_energy_change(folder) -> float:
    data = np.genfromtxt(folder / "diagnostics.csv", delimiter=",", names=True)
    t, e = data["time"], data["kinetic_energy"]
    before = np.interp(t[-1] * (1.0 - STEADY_WINDOW), t, e)
    return float(abs(e[-1] - before) / abs(e[-1]))


def evaluate(case, ctx) -> CaseResult:
    path = case.folder / "case.toml"
    ghia = read_ghia(reference_path(case.folder, case.data["case"]["references"][0], str(path)))
    series = case.data["reynolds"]
    for i, s in enumerate(series):
        require_keys(s, REYNOLDS_KEYS, f"{path} [[reynolds]] {i}", required={"re", "set", "dr"})
    requests = [(s, d) for s in series for d in s["dr"][ctx.tier]]
    runs = ctx.runner.run_all([RunRequest("run", case.scenes[0], tuple(s["set"]) + (f"numerics.dr={d!r}",)) for s, d in requests])
    bad = [r for r in runs if not r.ok]
    if bad:
        return CaseResult(case.name, case.kind, case.claim, [failed(case.name, "runs", bad[0].cause)])
    quantities = ("u error", "v error", "kinetic energy change")
    values = {q: {f"Re = {s['re']}": ([], []) for s in series} for q in quantities}
    rows = []
    fig, (ax_u, ax_v) = plt.subplots(1, 2, figsize=(11, 4.5))
    for (s, d), r in zip(requests, runs):
        re_ = s["re"]
        scene = resolved(r)
        U = float(next(b for b in scene["boundary"] if b["name"] == "lid")["velocity"][0])
        y, u, _ = last_line(r.folder / "probes" / "u_vertical.csv", along=1)
        x, _, v = last_line(r.folder / "probes" / "v_horizontal.csv", along=0)
        y_ref, u_ref = ghia[(re_, "u_at_x_0.5")]
        x_ref, v_ref = ghia[(re_, "v_at_y_0.5")]
        u_err = float(np.max(np.abs(np.interp(y_ref, y, u) - u_ref)) / U)
        v_err = float(np.max(np.abs(np.interp(x_ref, x, v) - v_ref)) / U)
        steady = kinetic_energy_change(r.folder)
        label = f"Re = {re_}"
        for q, value in zip(quantities, (u_err, v_err, steady)):
            values[q][label][0].append(d)
            values[q][label][1].append(value)
        rows.append([re_, d, int(r.summary["n_particles"]), int(r.summary["n_steps"]), u_err, v_err, steady] + cost_cells(r))
        ax_u.plot(u / U, y, "-", lw=1.2, label=f"Re = {re_}, dr = {d}")
        ax_v.plot(x, v / U, "-", lw=1.2, label=f"Re = {re_}, dr = {d}")
    for s in series:
        if s["dr"][ctx.tier]:
            ax_u.plot(*ghia[(s["re"], "u_at_x_0.5")][::-1], "ko" if s["re"] == 100 else "ks", ms=4, mfc="none",
                      label=f"Ghia et al. 1982, Re = {s['re']}")
            ax_v.plot(*ghia[(s["re"], "v_at_y_0.5")], "ko" if s["re"] == 100 else "ks", ms=4, mfc="none",
                      label=f"Ghia et al. 1982, Re = {s['re']}")
    ax_u.set(xlabel="u / U on x = L/2", ylabel="y / L")
    ax_v.set(xlabel="x / L", ylabel="v / U on y = L/2")
    ax_u.legend(fontsize=7)
    ax_v.legend(fontsize=7)
    fig.tight_layout()
    fig_path = ctx.figure_dir / "lid_driven_cavity.png"
    fig.savefig(fig_path, dpi=110)
    plt.close(fig)
    measured = {q: {label: Ladder(*pair) for label, pair in by_label.items()} for q, by_label in values.items()}
    table = Table("runs", ["Re", "dr", "particles", "steps", "max |u - u_Ghia| / U", "max |v - v_Ghia| / U",
                           "kinetic energy change (last 10 %)"] + COST_COLUMNS, rows)
    return CaseResult(case.name, case.kind, case.claim, [], [Figure("centre-line profiles against Ghia et al. (1982)", fig_path)],
                      [table], total_cost(runs), [], measured=measured)
