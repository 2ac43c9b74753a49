#!/usr/bin/env python3
"""Stage timings of `sluice run` on the dam break: microseconds per particle-step.

For each size (about 1e4, 4e4, 1.6e5 fluid particles) and each PPE option (BiCGSTAB + Jacobi,
BiCGSTAB + ILUT, UMFPACK; warm start on) it runs a short dam break of a fixed number of steps,
`--repeats` times, and reports medians over the repeats of:
  - neighbours, operators, PPE assembly, PPE solve: the solver's own per-step stage timers
    (diagnostics.csv), summed over the steps after the first `--warmup` ones;
  - other: the rest of seconds_step (energy and volume sums in the run loop);
  - output: the cost of one snapshot + probe write, measured by a second run per size with
    a write after every step (its run overhead wall - sum(seconds_step) minus that of the plain
    BiCGSTAB + Jacobi run, per extra write), amortised at the scene's own output interval
    (0.05 s) at the bench's time step; the per-write cost is reported too;
  - PPE iterations per step, peak resident memory per fluid particle.
"Per particle" means per fluid (free) particle. Targets (from the issue, at 1.6e5 particles on
two cores): everything but the PPE (neighbours + operators + other + output) <= 1.5 us, the PPE
(assembly + solve) with the best option <= 4 us per particle-step, memory <= 2 kB per particle.

The time step is held at dt_max = 0.9 of the viscous bound 0.125 h^2 / nu, so every size runs
the same number of steps (unless a smaller bound is active, then it runs more, all counted).

Usage: bench/run_bench.py [--quick] [--build build] [--timeout 120] [--repeat-cutoff 45]
Writes bench/results/bench.md and bench/results/bench.json.
"""
import argparse
import csv
import datetime
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "bench" / "dam_break_bench.toml"
NU = 1e-2  # the scene's fluid_properties.nu
H_OVER_DR = 2.0  # the scene's numerics.h_over_dr
SCENE_OUTPUT_INTERVAL = 0.05  # the scene's output.interval, for amortising the output stage

# dr for 1 x 2 m of fluid: n = 2 / dr^2 (the lattice gives slightly fewer, see the table).
SIZES = {"2.5e3": 0.02828, "1e4": 0.01414, "4e4": 0.00707, "1.6e5": 0.003536}
DEFAULT_SIZES = ["1e4", "4e4", "1.6e5"]  # 2.5e3 on request (--sizes), for the AMG threshold
OPTIONS = {
    "bicgstab+jacobi": {"pressure.solver": "bicgstab", "pressure.preconditioner": "jacobi"},
    "bicgstab+ilut": {"pressure.solver": "bicgstab", "pressure.preconditioner": "ilut"},
    "hypre bicgstab+boomeramg": {"pressure.solver": "bicgstab", "pressure.preconditioner": "boomeramg"},
    "direct (UMFPACK)": {"pressure.solver": "direct"},
}
STAGES = ["neighbours", "operators", "ppe_assembly", "ppe_solve"]
# The AMG setup-reuse study (--amg-reuse): solves on one setup (pressure.amg_setup_reuse).
AMG_REUSE = [1, 2, 5, 10, 20]
TARGET_NON_PPE_US = 1.5
TARGET_PPE_US = 4.0
TARGET_BYTES = 2000.0


def dt_max(dr):
    h = H_OVER_DR * dr
    return 0.9 * 0.125 * h * h / NU


def run_once(binary, out, dr, n_steps, options, output_every_step, timeout):
    dt = dt_max(dr)
    sets = {
        "numerics.dr": repr(dr),
        "time.end": repr(n_steps * dt),
        "time.dt_max": repr(dt),
        "output.interval": repr(dt if output_every_step else 1e3),
        "pressure.warm_start": "true",
        **options,
    }
    cmd = [str(binary), "run", str(SCENE), "--out", str(out)]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    shutil.rmtree(out, ignore_errors=True)
    load_before = os.getloadavg()[0]
    t0 = time.monotonic()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"status": "timeout", "wall_s": time.monotonic() - t0, "load_before": load_before}
    if proc.returncode != 0:
        return {"status": f"exit {proc.returncode}", "stderr": proc.stderr[-500:], "load_before": load_before}
    summary = json.loads((out / "summary.json").read_text())
    rows = list(csv.DictReader((out / "diagnostics.csv").open()))
    n_writes = len(list((out / "snapshots").glob("snap_*.h5")))
    shutil.rmtree(out / "snapshots", ignore_errors=True)  # keep results/ small
    return {"status": "ok", "wall_s": time.monotonic() - t0, "summary": summary, "rows": rows, "n_writes": n_writes,
            "load_before": load_before, "load_after": os.getloadavg()[0]}


def stage_us(run, warmup):
    """us per particle-step per stage over the steps after the warm-up ones."""
    n_free = run["summary"]["n_free"]
    rows = run["rows"][warmup:]
    ps = n_free * len(rows)
    out = {s: 1e6 * sum(float(r[f"seconds_{s}"]) for r in rows) / ps for s in STAGES}
    step = 1e6 * sum(float(r["seconds_step"]) for r in rows) / ps
    out["other"] = step - sum(out[s] for s in STAGES)
    out["iterations"] = sum(int(r["ppe_iterations"]) for r in rows) / len(rows)
    out["ppe_setup"] = 1e6 * sum(float(r.get("seconds_ppe_setup", 0.0)) for r in rows) / ps
    out["bytes_per_particle"] = run["summary"]["peak_memory_mib"] * 2**20 / n_free
    out["dt"] = float(rows[-1]["dt"])
    out["n_measured_steps"] = len(rows)
    out["overhead_s"] = run["summary"]["wall_time_s"] - sum(float(r["seconds_step"]) for r in run["rows"])
    return out


def amg_reuse_study(binary, work, args):
    """PPE solve time (setup included) and iterations per step when one AMG setup serves k steps."""
    dr = SIZES[args.amg_reuse_size]
    table = []
    for k in AMG_REUSE:
        options = {**OPTIONS["hypre bicgstab+boomeramg"], "pressure.amg_setup_reuse": str(k),
                   "pressure.amg_refresh_ratio": repr(args.amg_refresh_ratio)}
        stats = []
        for rep in range(args.repeats):
            run = run_once(binary, work / f"amg_{k}_{rep}", dr, args.amg_reuse_steps, options, False,
                           args.timeout)
            print(f"amg reuse {k} #{rep}: {run['status']} (load {run['load_before']:.2f})", flush=True)
            if run["status"] != "ok":
                break
            rows = run["rows"][args.warmup:]
            n_free = run["summary"]["n_free"]
            iterations = [int(r["ppe_iterations"]) for r in rows]
            setup = [float(r["seconds_ppe_setup"]) for r in rows]
            solve = [float(r["seconds_ppe_solve"]) for r in rows]
            stats.append({
                "n_free": n_free,
                "solve_us": 1e6 * sum(solve) / (n_free * len(rows)),
                "setup_us": 1e6 * sum(setup) / (n_free * len(rows)),
                "fresh_setup_s": statistics.median([s for s in setup if s > 0.0] or [0.0]),
                "iterations": sum(iterations) / len(rows),
                "max_iterations": max(iterations),
                "iterations_by_age": iterations_by_age(iterations, setup),
                "load": max(run["load_before"], run["load_after"]),
            })
        if not stats:
            continue
        entry = {"k": k, "n_runs": len(stats)}
        for key in ("n_free", "solve_us", "setup_us", "fresh_setup_s", "iterations", "max_iterations", "load"):
            values = [st[key] for st in stats]
            entry[key] = median_of(values)
            entry[key + "_range"] = (min(values), max(values))
        entry["iterations_by_age"] = stats[0]["iterations_by_age"]
        table.append(entry)
    return table


def iterations_by_age(iterations, setup_seconds):
    """Mean iterations by the solve's place on its setup (1 = right after the setup), the places
    counted from the steps that report a setup; steps before the first one are left out."""
    by_age, age = {}, None
    for it, setup in zip(iterations, setup_seconds):
        age = 1 if setup > 0.0 else (None if age is None else age + 1)
        if age is not None:
            by_age.setdefault(age, []).append(it)
    return {age: sum(v) / len(v) for age, v in sorted(by_age.items())}


def amg_reuse_markdown(table, size, steps, ratio):
    lines = [
        "", f"## AMG setup reuse ({size}, {steps} steps per run, pressure.amg_refresh_ratio = {ratio})", "",
        "PPE solve = setup + iterations, us per particle-step (median over runs, [min, max]); "
        "setup = the setup's share; fresh setup = seconds of one setup; "
        "iterations by age = mean iterations of the i-th solve on one setup (first run).", "",
        "| setup reused for k steps | PPE solve | setup share | fresh setup s | iters/step | max iters "
        "| iterations by age | load |",
        "|---:|---:|---:|---:|---:|---:|---|---:|",
    ]
    for e in table:
        lo, hi = e["solve_us_range"]
        ages = ", ".join(f"{v:.1f}" for v in e["iterations_by_age"].values())
        lines.append(f"| {e['k']} | {e['solve_us']:.2f} [{lo:.2f}, {hi:.2f}] | {e['setup_us']:.2f} | "
                     f"{e['fresh_setup_s']:.3f} | {e['iterations']:.1f} | {e['max_iterations']:.0f} | "
                     f"{ages} | {e['load']:.2f} |")
    return "\n".join(lines) + "\n"


def median_of(values):
    return statistics.median(values) if values else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="1e4 only, 1 repeat")
    ap.add_argument("--build", default=str(ROOT / "build"), help="CMake build folder")
    ap.add_argument("--steps", type=int, default=10, help="steps per run")
    ap.add_argument("--warmup", type=int, default=2, help="first steps left out of the timings")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--output-steps", type=int, default=4, help="steps of the output-timing run (0: no output timing)")
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds per run before it is cut off")
    ap.add_argument("--repeat-cutoff", type=float, default=45.0,
                    help="a configuration whose first run takes longer is not repeated")
    ap.add_argument("--threads", type=int, default=2, help="OMP_NUM_THREADS")
    ap.add_argument("--amg-reuse", action="store_true",
                    help="only the AMG setup-reuse study (setup reused for k steps, k in AMG_REUSE)")
    ap.add_argument("--amg-reuse-size", default="4e4", choices=list(SIZES))
    ap.add_argument("--amg-refresh-ratio", type=float, default=2.0,
                    help="pressure.amg_refresh_ratio in the reuse study")
    ap.add_argument("--amg-reuse-steps", type=int, default=22, help="steps per reuse-study run")
    ap.add_argument("--sizes", nargs="+", choices=list(SIZES), help="sizes to run (default: all)")
    ap.add_argument("--options", nargs="+", choices=list(OPTIONS), help="PPE options (default: all)")
    args = ap.parse_args()
    sizes = {k: SIZES[k] for k in (["1e4"] if args.quick else DEFAULT_SIZES)}
    if args.sizes:
        sizes = {k: SIZES[k] for k in args.sizes}
    options_run = {k: OPTIONS[k] for k in (args.options or OPTIONS)}
    repeats = 1 if args.quick else args.repeats
    os.environ["OMP_NUM_THREADS"] = str(args.threads)

    results_dir = ROOT / "bench" / "results"
    work = results_dir / "runs"
    work.mkdir(parents=True, exist_ok=True)
    # A private copy, so that a rebuild during the bench cannot swap the binary under it.
    binary = results_dir / "sluice"
    shutil.copy2(Path(args.build) / "solver" / "sluice", binary)
    version = subprocess.run([str(binary), "version"], capture_output=True, text=True).stdout.strip()
    started = time.monotonic()

    if args.amg_reuse:
        reuse = amg_reuse_study(binary, work, args)
        md = (f"# AMG setup reuse: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M UTC}, "
              f"`{version}`, {cpu_model()}, OMP_NUM_THREADS={args.threads}\n"
              + amg_reuse_markdown(reuse, args.amg_reuse_size, args.amg_reuse_steps,
                                   args.amg_refresh_ratio))
        (results_dir / "amg_reuse.json").write_text(json.dumps(reuse, indent=2) + "\n")
        (results_dir / "amg_reuse.md").write_text(md)
        shutil.rmtree(work, ignore_errors=True)
        print(md)
        return

    table = []
    for size, dr in sizes.items():
        plain_overheads = []
        for name, options in options_run.items():
            stats, statuses = [], []
            for rep in range(repeats):
                run = run_once(binary, work / f"{size}_{rep}", dr, args.steps, options, False, args.timeout)
                statuses.append(run["status"])
                print(f"{size} {name} #{rep}: {run['status']} (load {run['load_before']:.2f})", flush=True)
                if run["status"] != "ok":
                    break  # a run cut off once is not repeated
                if run["wall_s"] > args.repeat_cutoff:
                    statuses.append(f"not repeated: {run['wall_s']:.0f} s > {args.repeat_cutoff:.0f} s")
                    repeat_stop = True
                else:
                    repeat_stop = False
                stats.append(stage_us(run, args.warmup))
                stats[-1]["n_free"] = run["summary"]["n_free"]
                stats[-1]["load"] = max(run["load_before"], run["load_after"])
                if name == "bicgstab+jacobi":
                    plain_overheads.append(stats[-1]["overhead_s"])
                if repeat_stop:
                    break
            entry = {"size": size, "dr": dr, "option": name, "statuses": statuses, "n_runs": len(stats)}
            if stats:
                for key in stats[0]:
                    entry[key] = median_of([s[key] for s in stats])
            else:
                entry["n_free"] = None
                entry["timeout_lower_bound_us"] = 1e6 * args.timeout / (2.0 / dr**2 * args.steps)
            table.append(entry)
        # The output stage: the extra overhead of a run writing after every step.
        per_write = []
        for rep in range(repeats if plain_overheads and args.output_steps > 0 else 0):
            run = run_once(binary, work / f"{size}_out_{rep}", dr, args.output_steps,
                           OPTIONS["bicgstab+jacobi"], True, args.timeout)
            print(f"{size} output #{rep}: {run['status']}", flush=True)
            if run["status"] != "ok" or not plain_overheads:
                break
            overhead = run["summary"]["wall_time_s"] - sum(float(r["seconds_step"]) for r in run["rows"])
            per_write.append((overhead - median_of(plain_overheads)) / max(run["n_writes"] - 1, 1))
        write_s = median_of(per_write)
        for entry in table:
            if entry["size"] != size or entry.get("n_free") is None or entry["n_runs"] == 0:
                continue
            steps_per_output = max(SCENE_OUTPUT_INTERVAL / entry["dt"], 1.0)
            entry["output_write_us_per_particle"] = None if write_s is None else 1e6 * write_s / entry["n_free"]
            entry["output"] = None if write_s is None else entry["output_write_us_per_particle"] / steps_per_output
            non_ppe = entry["neighbours"] + entry["operators"] + entry["other"] + (entry["output"] or 0.0)
            ppe = entry["ppe_assembly"] + entry["ppe_solve"]
            entry.update(non_ppe=non_ppe, ppe=ppe, total=non_ppe + ppe,
                         ratio_non_ppe=non_ppe / TARGET_NON_PPE_US, ratio_ppe=ppe / TARGET_PPE_US,
                         ratio_memory=entry["bytes_per_particle"] / TARGET_BYTES)

    meta = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "version": version,
        "machine": f"{platform.node()} {platform.processor() or platform.machine()}, {os.cpu_count()} cores",
        "cpu": cpu_model(),
        "omp_num_threads": args.threads,
        "steps": args.steps, "warmup": args.warmup, "repeats": repeats, "timeout_s": args.timeout,
        "bench_wall_s": time.monotonic() - started,
    }
    (results_dir / "bench.json").write_text(json.dumps({"meta": meta, "rows": table}, indent=2) + "\n")
    md = markdown(meta, table)
    (results_dir / "bench.md").write_text(md)
    shutil.rmtree(work, ignore_errors=True)
    print(md)


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def fmt(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def markdown(meta, table):
    lines = [
        "# Sluice stage benchmark: dam break",
        "",
        f"{meta['date']}, `{meta['version']}`, {meta['cpu']} ({meta['machine']}), "
        f"OMP_NUM_THREADS={meta['omp_num_threads']}. {meta['steps']} steps per run, first "
        f"{meta['warmup']} left out, median of {meta['repeats']} runs; run cut off after "
        f"{meta['timeout_s']:.0f} s. Bench wall time {meta['bench_wall_s']:.0f} s.",
        "",
        "Microseconds per fluid-particle-step. non-PPE = neighbours + operators + other + output; "
        "PPE = assembly + solve; (setup) = the AMG setup's share of the solve. Output amortised at one snapshot per 0.05 s of simulated time; "
        "write = one snapshot + probe write, us per particle. Ratios are measured / target "
        f"(non-PPE {TARGET_NON_PPE_US} us, PPE {TARGET_PPE_US} us, memory {TARGET_BYTES:.0f} B "
        "per particle; the targets apply at 1.6e5). load = 1-min load average (2 cores).",
        "",
        "| size | n_free | PPE option | neigh. | oper. | PPE asm. | PPE solve | (setup) | other | output | write "
        "| non-PPE | PPE | total | iters/step | B/particle | non-PPE/target | PPE/target | mem/target | load |",
        "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for e in table:
        if e["n_runs"] == 0:
            lines.append(f"| {e['size']} | - | {e['option']} | {' | '.join(['-'] * 16)} | "
                         f"{e['statuses'][0]} |")
            continue
        lines.append(
            f"| {e['size']} | {e['n_free']:.0f} | {e['option']} | {fmt(e['neighbours'])} | {fmt(e['operators'])} | "
            f"{fmt(e['ppe_assembly'])} | {fmt(e['ppe_solve'])} | {fmt(e.get('ppe_setup'))} | {fmt(e['other'])} | {fmt(e.get('output'), 3)} | "
            f"{fmt(e.get('output_write_us_per_particle'))} | {fmt(e.get('non_ppe'))} | {fmt(e.get('ppe'))} | "
            f"{fmt(e.get('total'))} | {fmt(e['iterations'], 1)} | {e['bytes_per_particle']:.0f} | "
            f"{fmt(e.get('ratio_non_ppe'))} | {fmt(e.get('ratio_ppe'))} | {fmt(e.get('ratio_memory'))} | "
            f"{fmt(e['load'])} |")
    cut = [e for e in table if e["n_runs"] < meta["repeats"]]
    if cut:
        lines += ["", "Configurations with fewer runs (cut off, failed, or first run too long to repeat):"]
        for e in cut:
            bound = e.get("timeout_lower_bound_us")
            extra = f"; > {bound:.0f} us per particle-step" if bound else ""
            lines.append(f"- {e['size']} {e['option']}: {', '.join(e['statuses'])}{extra}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
