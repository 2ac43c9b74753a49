#!/usr/bin/env python3
"""Wall time to a fixed simulated time, explicit against implicit viscous step (issue 14 item 5).

The low-Reynolds start-up of the periodic Poiseuille channel (verification/poiseuille_periodic/
channel.toml with nu = 1, g_x = 8: u_max = 1, Re = 1) from rest to t = 0.2, where the explicit
step's limit 0.125 h^2 / nu is far below the CFL (0.2 h / u_max) and force limits. For each dr it
runs `time.viscous_step = "explicit"` and `"implicit"` (the solver's own time-step rule: the
implicit run is limited by CFL and force only), `--repeats` times each, and reports the median wall
time [min, max], the steps, the relative L2 error of u_x at t = 0.2 against the series solution and
the ratio explicit / implicit of the median wall times.

Usage: bench/viscous_step_bench.py [--build build] [--dr 0.05 0.025] [--repeats 3]
Writes bench/results/viscous_step.md and prints it.
"""
import argparse
import datetime
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "verification" / "poiseuille_periodic" / "channel.toml"
NU, G, HEIGHT, END = 1.0, 8.0, 1.0, 0.2


def exact_startup(y, t):
    """u_x(y, t) from rest (the series of verification/speed_accuracy_poiseuille/evaluate.py)."""
    u = G / (2.0 * NU) * y * (HEIGHT - y)
    for n in range(1, 800, 2):
        k = n * np.pi / HEIGHT
        u -= 4.0 * G * HEIGHT**2 / (NU * n**3 * np.pi**3) * np.sin(k * y) * np.exp(-NU * k * k * t)
    return u


def run_once(binary, out, dr, viscous_step, dt_max=None):
    sets = {"numerics.dr": repr(dr), "fluid_properties.nu": repr(NU), "fluid_properties.gravity": f"[{G}, 0.0]",
            "time.end": repr(END), "output.interval": repr(END), "time.viscous_step": viscous_step}
    if dt_max is not None:
        sets["time.dt_max"] = repr(dt_max)
    cmd = [str(binary), "run", str(SCENE), "--out", str(out)]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    summary = json.loads((out / "summary.json").read_text())
    snap = sorted((out / "snapshots").glob("snap_*.h5"))[-1]
    with h5py.File(snap, "r") as f:
        y, u, free = f["position"][:, 1], f["velocity"][:, 0], f["kind"][:] == 0
    ref = exact_startup(y[free], summary["time"])
    error = float(np.sqrt(np.sum((u[free] - ref) ** 2) / np.sum(ref**2)))
    return wall, int(summary["n_steps"]), int(summary.get("n_particles", 0)), error


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=str(ROOT / "build"))
    parser.add_argument("--dr", type=float, nargs="+", default=[0.05, 0.025])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--factors", type=float, nargs="*", default=[4.0],
                        help="implicit runs also at dt = factor x the explicit limit (time.dt_max)")
    args = parser.parse_args()
    results = ROOT / "bench" / "results"
    results.mkdir(parents=True, exist_ok=True)
    binary = results / "sluice_viscous"
    shutil.copy2(Path(args.build) / "solver" / "sluice", binary)  # a rebuild does not change it
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    lines = [f"# Explicit against implicit viscous step, {datetime.date.today()}, commit {commit}", "",
             f"`bench/viscous_step_bench.py --dr {' '.join(map(str, args.dr))} --repeats {args.repeats}`: "
             f"periodic Poiseuille start-up at Re = 1 (nu = {NU}, g_x = {G}) from rest to t = {END}, one thread, "
             f"wall time median [min, max] of {args.repeats} runs; error: relative L2 of u_x against the series.",
             f"Implicit at factors {' '.join(f'{f:g}' for f in args.factors)} of the explicit limit: `time.dt_max`.", "",
             "| dr | particles | viscous step | steps | wall time (s) | error | explicit / implicit wall time | load |",
             "|---:|---:|---|---:|---:|---:|---:|---:|"]
    for dr in args.dr:
        dt_e = 0.125 * (2.0 * dr) ** 2 / NU  # the explicit limit at h = 2 dr
        variants = [("explicit", "explicit", None), ("implicit", "implicit (CFL, force limits)", None)]
        variants += [("implicit", f"implicit at {f:g} x the explicit limit", f * dt_e) for f in args.factors]
        explicit_median = None
        for step, label, dt_max in variants:
            walls, loads = [], []
            for i in range(args.repeats):
                loads.append(os.getloadavg()[0])
                wall, n_steps, n_particles, error = run_once(binary, results / f"viscous_{step}_{dr}", dr, step, dt_max)
                walls.append(wall)
            median = statistics.median(walls)
            explicit_median = explicit_median or median
            ratio = f"{explicit_median / median:.1f}" if step == "implicit" else ""
            lines.append(f"| {dr} | {n_particles} | {label} | {n_steps} | {median:.2f} [{min(walls):.2f}, "
                         f"{max(walls):.2f}] | {error:.2e} | {ratio} | {statistics.median(loads):.1f} |")
            print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    (results / "viscous_step.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
