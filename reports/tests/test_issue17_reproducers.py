"""Every reproducer of issue 17's "What was found" list, run against the built `sluice`, with the
outcome it must have now: exit 2 naming the file (or --set / --out), key and value; exit 3 with
the step, time and cause; exit 4 for a signal; or a run that completes (exit 0). Never a signal,
never exit 1, nothing outside --out. Items the fault matrix (test_fault_matrix.py), the command
line contract (test_cli_contract.py) or the C++ unit tests already cover in the same form are
named in COVERED_ELSEWHERE rather than repeated; the rest are here, each a few tenths of a second
on the fuzz seeds (reports/tests/fuzz_seeds)."""

import json
import os
import random
import signal
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SLUICE = ROOT / "build" / "solver" / "sluice"
SEEDS = Path(__file__).resolve().parent / "fuzz_seeds"
CHANNEL = ROOT / "verification" / "poiseuille_periodic" / "channel.toml"
ENV = dict(os.environ, OMP_NUM_THREADS="1")

pytestmark = pytest.mark.skipif(not SLUICE.is_file(), reason="build/solver/sluice not built")

COVERED_ELSEWHERE = {
    "dotted header 32,000 deep": "test_cli_contract::test_keys_nested_32000_deep_are_bad_input_not_a_stack_overflow",
    "non-UTF-8 scene path": "test_cli_contract::test_a_scene_path_that_is_not_utf8_runs_and_its_summary_parses",
    "--set $'\\xff=1'": "test_cli_contract::test_a_set_key_that_is_not_utf8_is_bad_input",
    "OUT/summary.json a directory": "test_cli_contract::test_an_output_folder_that_cannot_take_a_summary_is_exit_2",
    "full disk (injected)": "test_fault_matrix::test_a_full_disk_is_exit_3_with_the_cause",
    "coarser dr on restart": "test_fault_matrix::test_a_damaged_or_foreign_checkpoint_is_exit_2",
    "vertex_id, kind = 99, NaN time": "restart_check_2d_test: DamagedValuesAreRefusedNamingTheItem",
    "kill -9, torn CSV row": "test_fault_matrix::test_kill_9_then_restart_continues_bit_for_bit_with_no_torn_row",
    "dr = 1e-300, boundary.x, 0x0, newline in --set, dimension, hydrostatic_level nan, "
    "output.interval 1e-9, nu 1e9": "test_cli_contract::test_bad_overrides_are_exit_2_naming_the_key",
    "run /dev/zero": "test_cli_contract::test_a_file_that_is_not_a_scene_is_bad_input",
    "gamma next to a corner": "gamma_2d_test: NextToACornerIsThetaOverTwoPi",
    "Ctrl-C / SIGTERM": "test_fault_matrix::test_a_signal_stops_with_a_checkpoint_and_restart_continues_bit_for_bit",
}


def sluice(*args, timeout=120, **kwargs) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(SLUICE), *map(str, args)], capture_output=True, text=True, env=ENV,
                          timeout=timeout, **kwargs)
    assert proc.returncode >= 0, f"killed by signal {-proc.returncode}: {proc.stderr}"
    assert proc.returncode != 1, proc.stderr
    return proc


def with_set(scene: Path, out: Path, *overrides: str, command: str = "run", extra=()) -> list[str]:
    args = [command, scene, "--out", out]
    for o in overrides:
        args += ["--set", o]
    return [*args, *extra]


def summary(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text(encoding="utf-8"))


TANK = SEEDS / "tank.toml"
OPEN = SEEDS / "open_channel.toml"
OPERATORS = SEEDS / "operators.toml"

# (name, scene, overrides, command, expected exit, fragments of stderr that must appear)
BAD_INPUT = [
    ("1e300 coordinate", TANK, ["boundary.0.points=[[0, 0], [1e300, 0], [1.2, 0.8], [0, 0.8]]"], "run", 2,
     ["'boundary.0' has the point (1e+300, 0)"]),
    ("1e9 particles", TANK, ["numerics.dr=2e-5"], "run", 2, ["over the budget: particles"]),
    ("probe name with /", TANK, ['probe.0.name="a/b"'], "run", 2, ["'probe.0.name'"]),
    ("probe named ../../x", TANK, ['probe.0.name="../../x"'], "run", 2, ["'probe.0.name'"]),
    ("probe with an absolute path", TANK, ['probe.0.name="/tmp/x"'], "run", 2, ["'probe.0.name'"]),
    ("fluid box to y = 1e9", OPERATORS, ["fluid.0.box.max=[1.0, 1e9]"], "operators", 2,
     ["key 'fluid.0' has the point (1, 1000000000), 1e+10 dr from the origin"]),
    ("fluid box to y = 1e6", OPERATORS, ["fluid.0.box.max=[1.0, 1e6]"], "operators", 2,
     ["over the budget: particles"]),
    ("a box at 1e17", OPERATORS, ["fluid.0.box.min=[1e17, 0]", "fluid.0.box.max=[1.00000000000001e17, 1]"],
     "operators", 2, ["'fluid.0' has the point"]),
    ("n_points = 1e9 in a line probe", OPEN, ["probe.0.n_points=1000000000"], "run", 2, ["'probe.0.n_points'"]),
    ("gravity 1e9", TANK, ["fluid_properties.gravity=[0, -1e9]", "time.end=100"], "run", 2,
     ["over the budget: ", "steps"]),
    ("a comma in an opening name", OPEN, ['boundary.1.name="out,let"'], "run", 2, ["'boundary.1.name'"]),
    ("a newline in an opening name", OPEN, ['boundary.1.name="out\\nlet"'], "run", 2, ["'boundary.1.name'"]),
    ("NaN operator coefficient", OPERATORS, ["operator_check.cxx=nan"], "operators", 2, ["'operator_check.cxx' = nan"]),
    ("a fluid region wholly outside the walls", TANK,
     ["fluid.0.polygon=[[1.05, 0.05], [1.19, 0.05], [1.19, 0.2]]"], "run", 2,
     ["fluid region 'water' lies outside the boundaries", "of its lattice points at dr = 0.1"]),
    ("a zero-area polygon", TANK, ["fluid.0.polygon=[[0.1, 0.1], [0.9, 0.1], [0.5, 0.1]]"], "run", 2,
     ["'fluid.0' ('water') encloses ", "m^2, less than half a lattice cell"]),
    ("solitary amplitude > depth", OPEN,
     ['boundary.3.profile="solitary"', "boundary.3.amplitude=2.0", "boundary.3.depth=1.0"], "run", 2,
     ["'boundary.3.amplitude' = 2 must be less than depth = 1"]),
    ("a probe outside the domain", TANK, ["probe.0.at=[5.0, 0.5]"], "run", 2, ["'probe.0.at' = (5, 0.5) lies outside"]),
    # inside the boundaries' box, beyond the tank's sloping wall (x = 1.025 at y = 0.1)
    ("a probe outside the walls", TANK, ["probe.0.at=[1.15, 0.1]"], "run", 2,
     ["key 'probe.0.at' ('bottom'): the point (1.15, 0.1) lies outside the walls or inside a solid"]),
    ("free_surface_threshold = 1e9", TANK, ["pressure.free_surface_threshold=1e9"], "run", 2,
     ["'pressure.free_surface_threshold' = 1000000000 must be below 2"]),
]


@pytest.mark.parametrize("name, scene, overrides, command, status, fragments", BAD_INPUT,
                         ids=[c[0] for c in BAD_INPUT])
def test_a_reproducer_is_exit_2_naming_the_key(tmp_path, name, scene, overrides, command, status, fragments):
    out = tmp_path / "out"
    start = time.monotonic()
    proc = sluice(*with_set(scene, out, *overrides, command=command), timeout=60)
    assert proc.returncode == status, proc.stderr
    for f in fragments:
        assert f in proc.stderr, proc.stderr
    assert str(scene) in proc.stderr
    assert summary(out)["status"] == "invalid_input"
    assert time.monotonic() - start < 60  # refused before anything big is allocated or swept


def test_a_line_probe_leaving_the_walls_is_refused(tmp_path):
    scene = tmp_path / "tank.toml"
    scene.write_text(TANK.read_text() + '[[probe]]\nname = "across"\nkind = "line"\n'
                     'from = [0.5, 0.1]\nto = [1.15, 0.1]\nn_points = 14\n')
    proc = sluice(*with_set(scene, tmp_path / "out"), timeout=60)
    assert proc.returncode == 2, proc.stderr
    # the first of its points beyond dr/2 from the sloping wall: x = 0.5 + 12 * 0.05 = 1.1
    assert f"{scene}: key 'probe.1' ('across') (its point 12 of 14): the point (1.1, 0.1) lies outside the walls" in proc.stderr
    assert summary(tmp_path / "out")["status"] == "invalid_input"


def test_a_probe_on_a_wall_runs(tmp_path):
    # within dr/2 of the sloping wall, outside it: on the wall, allowed (as the dam break's floor
    # line ends on its side walls)
    proc = sluice(*with_set(TANK, tmp_path / "out", "probe.0.at=[1.04, 0.1]"), timeout=60)
    assert proc.returncode == 0, proc.stderr


def test_two_probes_with_one_name_are_refused(tmp_path):
    scene = tmp_path / "tank.toml"
    scene.write_text(TANK.read_text() + '[[probe]]\nname = "bottom"\nat = [0.5, 0.2]\n')
    proc = sluice("run", scene, "--out", tmp_path / "out")
    assert proc.returncode == 2 and "'probe.1.name' = \"bottom\" is the name of another probe" in proc.stderr


def test_a_fluid_region_partly_outside_the_walls_runs_with_a_warning(tmp_path):
    """The tank's water box reaches past the sloping wall (as verification/hydrostatic_tank's does):
    the lattice points outside are dropped, and the run says how many."""
    out = tmp_path / "out"
    proc = sluice(*with_set(TANK, out, "fluid.0.polygon=[[0, 0], [1.3, 0], [1.3, 0.5], [0, 0.5]]",
                            "time.end=0.025"))
    assert proc.returncode == 0, proc.stderr
    warning = [l for l in proc.stderr.splitlines() if l.startswith("sluice: warning: ")]
    assert len(warning) == 1, proc.stderr
    assert f"{TANK}: fluid region 'water': " in warning[0]
    assert "lattice points (" in warning[0] and "%) lie outside the boundaries and are dropped" in warning[0]
    assert "lie outside the boundaries" in summary(out)["warnings"]
    # the seed's own polygon follows the wall: no warning
    proc = sluice(*with_set(TANK, tmp_path / "plain", "time.end=0.025"))
    assert proc.returncode == 0 and "warning" not in proc.stderr, proc.stderr


def test_a_20000_point_wall_polyline_is_checked_and_runs(tmp_path):
    """The crossing check compared 2e8 pairs (minutes); binned on a grid it is a few per edge.
    Points dr apart run (set-up only: --dry-run); points 1/2000 dr apart are refused by the
    budget (8000 segments in every support would take minutes), not left to hang."""
    seed_points = "points = [[0.0, 0.0], [1.0, 0.0], [1.2, 0.8], [0.0, 0.8]]"
    for spacing, status in [(0.1, 0), (5e-5, 2)]:
        pts = [[round(k * spacing, 10), 0.0] for k in range(20001)] + [[20000 * spacing, 0.8], [0.0, 0.8]]
        scene = tmp_path / f"long_{spacing}.toml"
        scene.write_text(TANK.read_text().replace(seed_points, "points = " + json.dumps(pts)))
        out = tmp_path / f"out_{spacing}"
        proc = sluice("run", scene, "--out", out, "--dry-run", timeout=300)
        assert proc.returncode == status, proc.stderr
        if status == 2:
            assert "over the budget: boundary neighbour pairs" in proc.stderr, proc.stderr
            assert "boundary edge pairs" not in proc.stderr, proc.stderr
        else:
            assert summary(out)["status"] == "dry_run"


@pytest.mark.parametrize("name, scene, overrides", [
    ("shifting 1e300", TANK, ["shifting.coefficient=1e300"]),
    ("a 1e6 m/s inflow", OPEN, ["boundary.3.speed=1e6", "time.end=1e-4", "output.interval=1e-4"]),
], ids=["shifting 1e300", "1e6 m/s inflow"])
def test_a_particle_flung_far_fails_the_run_with_its_step(tmp_path, name, scene, overrides):
    out = tmp_path / "out"
    proc = sluice(*with_set(scene, out, *overrides), timeout=120)
    assert proc.returncode in (0, 3), proc.stderr
    if proc.returncode == 3:
        assert "sluice: run failed at step " in proc.stderr and ", t = " in proc.stderr
        s = summary(out)
        assert s["status"] == "failed" and s["cause"]
        rows = (out / "diagnostics.csv").read_text().splitlines()
        assert len(rows) >= 1 and all(r.count(",") == rows[0].count(",") for r in rows)


def run_then(tmp_path: Path, scene: Path = CHANNEL, *overrides: str) -> Path:
    out = tmp_path / "out"
    proc = sluice(*with_set(scene, out, "time.end=0.05", "output.interval=0.025", *overrides))
    assert proc.returncode == 0, proc.stderr
    return out


def test_a_restart_with_a_changed_periodic_range_is_refused(tmp_path):
    out = run_then(tmp_path)
    proc = sluice(*with_set(CHANNEL, out, "time.end=0.1", "periodic.x=[0.0, 0.55]",
                            "boundary.0.points=[[0.0, 0.0], [0.55, 0.0]]",
                            "boundary.1.points=[[0.55, 1.0], [0.0, 1.0]]",
                            "fluid.0.box.max=[0.55, 1.0]", extra=["--restart"]))
    assert proc.returncode == 2 and "written by another scene" in proc.stderr, proc.stderr


def test_a_restart_from_another_scenes_checkpoint_is_refused(tmp_path):
    out = run_then(tmp_path, TANK)
    proc = sluice(*with_set(CHANNEL, out, "time.end=0.1", extra=["--restart"]))
    assert proc.returncode == 2 and "written by another scene" in proc.stderr, proc.stderr


def test_a_restart_with_a_moved_wall_is_refused(tmp_path):
    out = run_then(tmp_path, TANK)
    proc = sluice(*with_set(TANK, out, "boundary.0.points=[[0.0, 0.0], [1.0, 0.0], [1.25, 0.8], [0.0, 0.8]]",
                            extra=["--restart"]))
    assert proc.returncode == 2 and "written by another scene: 'boundary' differ" in proc.stderr, proc.stderr


def test_40_byte_damaged_checkpoints_are_each_refused(tmp_path):
    """Of 40 byte-damaged checkpoints 2 segfaulted and 16 resumed silently: each is exit 2 now."""
    out = run_then(tmp_path, TANK)
    good = (out / "checkpoint.h5").read_bytes()
    rng = random.Random(40)
    outcomes = []
    for _ in range(40):
        data = bytearray(good)
        at = rng.randrange(len(data))
        data[at] ^= 1 << rng.randrange(8)
        (out / "checkpoint.h5").write_bytes(bytes(data))
        proc = sluice(*with_set(TANK, out, extra=["--restart"]))
        outcomes.append((at, proc.returncode, proc.stderr.strip().splitlines()[-1:]))
    assert all(code == 2 for _, code, _ in outcomes), outcomes


def test_a_read_only_output_folder_is_exit_2(tmp_path):
    """A read-only --out (as root, permission bits do not stop writes: a read-only bind mount does)."""
    out = tmp_path / "ro"
    out.mkdir()
    probe = subprocess.run(["unshare", "-r", "-m", "sh", "-c", f"mount --bind -o ro {out} {out} && mount -o remount,bind,ro {out} {out}"],
                           capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip(f"cannot make a read-only mount here (unshare/mount: {probe.stderr.strip()})")
    script = (f"mount --bind {out} {out} && mount -o remount,bind,ro {out} {out} && "
              f"exec {SLUICE} run {TANK} --out {out} --set time.end=0.025")
    proc = subprocess.run(["unshare", "-r", "-m", "sh", "-c", script], capture_output=True, text=True, env=ENV, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert f"--out {out}" in proc.stderr and "Read-only file system" in proc.stderr, proc.stderr


def test_1100_probes_with_1024_file_descriptors_is_exit_3_with_a_summary(tmp_path):
    import resource

    scene = tmp_path / "probes.toml"
    text = TANK.read_text()
    for i in range(1100):
        text += f'\n[[probe]]\nname = "p{i}"\nat = [0.5, 0.3]\n'
    scene.write_text(text)
    proc = sluice("run", scene, "--out", tmp_path / "out",
                  preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_NOFILE, (1024, 1024)))
    assert proc.returncode == 3, proc.stderr
    assert "Too many open files" in proc.stderr
    assert summary(tmp_path / "out")["status"] == "failed"


def test_nothing_is_written_outside_out(tmp_path):
    """The probe names that once wrote outside --out, now refused, leave nothing above it."""
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    for name in ["../../x", "../x", "/tmp/x"]:
        sluice(*with_set(TANK, work / "out", f'probe.0.name="{name}"'))
    assert sorted(p.name for p in tmp_path.rglob("*") if p.is_file() and "out" not in p.parts) == []
