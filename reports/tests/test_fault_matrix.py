"""Fault matrix of `sluice run` and `sluice operators` (issue 17), each fault with its named outcome:

- SIGINT / SIGTERM: exit 4, status "interrupted", a checkpoint; --restart continues bit for bit;
- kill -9 at a random step: --restart from the last checkpoint continues bit for bit, every
  time-series row whole and none repeated; the default (wall-clock) checkpoint makes this work
  without output.checkpoint_interval;
- a full disk (writes past RLIMIT_FSIZE fail with EFBIG): exit 3 with the cause, a summary;
- a real full disk (a small tmpfs in a private mount namespace, skipped where it cannot be
  mounted): exit 3 with ENOSPC named, no torn row, no empty summary, no temporary left;
- SIGINT / SIGTERM during `sluice operators`: exit 4, status "interrupted", no particles.csv;
- a damaged checkpoint, another scene's checkpoint: exit 2 naming what differs.
The runs are the periodic Poiseuille channel for 2 s (160 steps), single-threaded so that two
runs are comparable bit for bit."""

import csv
import json
import os
import random
import resource
import signal
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SLUICE = ROOT / "build" / "solver" / "sluice"
CHANNEL = ROOT / "verification" / "poiseuille_periodic" / "channel.toml"
SETTINGS = ["time.end=2.0", "output.interval=0.25"]
ENV = dict(os.environ, OMP_NUM_THREADS="1")

pytestmark = pytest.mark.skipif(not SLUICE.is_file(), reason="build/solver/sluice not built")


def command(out: Path, *extra: str, restart: bool = False) -> list[str]:
    args = [str(SLUICE), "run", str(CHANNEL), "--out", str(out)]
    for s in [*SETTINGS, *extra]:
        args += ["--set", s]
    return args + (["--restart"] if restart else [])


def run(out: Path, *extra: str, restart: bool = False, **kwargs) -> subprocess.CompletedProcess:
    proc = subprocess.run(command(out, *extra, restart=restart), capture_output=True, text=True, env=ENV,
                          timeout=300, **kwargs)
    assert proc.returncode >= 0, f"killed by signal {-proc.returncode}"
    return proc


def wait_for(predicate, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    start = time.monotonic()
    while not predicate():
        assert proc.poll() is None, "the run ended before the fault was injected"
        assert time.monotonic() - start < timeout
        time.sleep(0.01)


def n_snapshots(out: Path) -> int:
    return len(list((out / "snapshots").glob("snap_*.h5"))) if (out / "snapshots").is_dir() else 0


def checksum(out: Path) -> int:
    import h5py  # Debian's python3-h5py (.ci/setup)

    with h5py.File(out / "checkpoint.h5", "r") as f:
        return int(f.attrs["checksum"])


def physics_rows(out: Path) -> list[list[str]]:
    """diagnostics.csv without its wall-time columns (seconds_*), which differ between runs."""
    with open(out / "diagnostics.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    keep = [i for i, name in enumerate(header) if not name.startswith("seconds_")]
    for row in body:
        assert len(row) == len(header), f"torn row {row}"
    return [[row[i] for i in keep] for row in body]


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """The uninterrupted run, with the checkpoint interval of the kill -9 case (dt lands on it)."""
    out = tmp_path_factory.mktemp("reference")
    assert run(out, "output.checkpoint_interval=0.07").returncode == 0
    return out


@pytest.fixture(scope="module")
def plain_reference(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("plain_reference")
    assert run(out).returncode == 0
    return out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_with_a_checkpoint_and_restart_continues_bit_for_bit(tmp_path, plain_reference, sig):
    out = tmp_path / "out"
    proc = subprocess.Popen(command(out), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
    wait_for(lambda: n_snapshots(out) >= 3, proc)
    proc.send_signal(sig)
    stderr = proc.communicate(timeout=60)[1].decode()
    assert proc.returncode == 4, stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert summary["cause"].startswith(signal.Signals(sig).name + " after step ")
    assert 0 < summary["time"] < 2.0
    resumed = run(out, restart=True)
    assert resumed.returncode == 0, resumed.stderr
    assert checksum(out) == checksum(plain_reference)
    assert physics_rows(out) == physics_rows(plain_reference)


@pytest.mark.parametrize("seed", [1, 2])
def test_kill_9_then_restart_continues_bit_for_bit_with_no_torn_row(tmp_path, reference, seed):
    out = tmp_path / "out"
    proc = subprocess.Popen(command(out, "output.checkpoint_interval=0.07"), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=ENV)
    wait_for(lambda: (out / "checkpoint.h5").exists(), proc)
    time.sleep(random.Random(seed).uniform(0.05, 0.6))
    if proc.poll() is None:
        proc.kill()
    proc.wait()
    resumed = run(out, "output.checkpoint_interval=0.07", restart=True)
    assert resumed.returncode == 0, resumed.stderr
    assert checksum(out) == checksum(reference)
    assert physics_rows(out) == physics_rows(reference)
    steps = [int(row[0]) for row in physics_rows(out)]
    assert steps == list(range(1, len(steps) + 1))


def test_the_default_checkpoint_is_periodic_so_kill_9_loses_little(tmp_path, plain_reference):
    out = tmp_path / "out"
    # checkpoint_wall_time = 0: a checkpoint at every output time (default 60 s of wall time).
    proc = subprocess.Popen(command(out, "output.checkpoint_wall_time=0"), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=ENV)
    wait_for(lambda: n_snapshots(out) >= 3, proc)
    proc.kill()
    proc.wait()
    assert (out / "checkpoint.h5").exists()
    resumed = run(out, "output.checkpoint_wall_time=0", restart=True)
    assert resumed.returncode == 0, resumed.stderr
    assert checksum(out) == checksum(plain_reference)


def test_a_full_disk_is_exit_3_with_the_cause(tmp_path):
    out = tmp_path / "out"

    def small_disk():  # writes past 20 kB fail with EFBIG instead of raising SIGXFSZ
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))

    proc = run(out, preexec_fn=small_disk)
    assert proc.returncode == 3, proc.stderr
    assert "File too large" in proc.stderr or "cannot write" in proc.stderr, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed"


def test_a_damaged_or_foreign_checkpoint_is_exit_2(tmp_path, plain_reference):
    out = tmp_path / "out"
    assert run(out, "time.end=0.5").returncode == 0
    proc = run(out, "numerics.dr=0.1", restart=True)
    assert proc.returncode == 2 and "written by another scene: 'numerics' differ" in proc.stderr, proc.stderr
    import h5py

    with h5py.File(out / "checkpoint.h5", "r") as f:
        at = f["real/pressure"].id.get_offset() + 8 * 17  # the stored pressure of particle 17
    data = bytearray((out / "checkpoint.h5").read_bytes())
    data[at] ^= 0x01
    (out / "checkpoint.h5").write_bytes(bytes(data))
    proc = run(out, restart=True)
    assert proc.returncode == 2, proc.stderr
    assert "checkpoint.h5: truncated or damaged: its bytes do not match its seal" in proc.stderr


def test_too_many_open_files_is_exit_3_with_a_summary(tmp_path):
    """More probes than file descriptors (ulimit -n): the probe files opened so far are closed
    again, so summary.json can still be written (the catch handler threw before)."""
    scene = tmp_path / "probes.toml"
    text = CHANNEL.read_text()
    for i in range(80):
        text += f'\n[[probe]]\nname = "p{i}"\nat = [0.25, 0.5]\n'
    scene.write_text(text)
    proc = subprocess.run([str(SLUICE), "run", str(scene), "--out", str(tmp_path / "out"), "--set", "time.end=0.1"],
                          capture_output=True, text=True, env=ENV, timeout=60,
                          preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_NOFILE, (48, 48)))
    assert proc.returncode == 3, proc.stderr
    assert "Too many open files" in proc.stderr
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["status"] == "failed"


def mount_tmpfs_or_skip(disk: Path) -> None:
    """A tmpfs needs a mount namespace: unshare -r -m (an unprivileged user namespace) or root."""
    try:
        probe = subprocess.run(["unshare", "-r", "-m", "sh", "-c", f"mount -t tmpfs -o size=64k sluice_test {disk}"],
                               capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as e:
        pytest.skip(f"no unshare here ({e}): the full disk is covered by the RLIMIT_FSIZE test")
    if probe.returncode != 0:
        pytest.skip("cannot mount a tmpfs here (no user namespaces or privileges: "
                    f"{probe.stderr.strip()}): the full disk is covered by the RLIMIT_FSIZE test")


@pytest.mark.parametrize("size", ["48k", "96k", "160k", "240k"])
def test_a_real_full_disk_is_exit_3_with_the_cause_and_no_torn_row(tmp_path, size):
    """A small tmpfs, mounted in a private namespace, fills during the run: ENOSPC (not EFBIG as
    with RLIMIT_FSIZE) from, by size, summary.json (48k), the checkpoint in HDF5 (96k, 240k) or
    the snapshot index (160k). The run fails with its step and the cause (exit 3), every
    time-series row is whole, and summary.json, if the disk could take it, parses (it is never an
    empty or torn file), and no temporary file is left."""
    disk, kept = tmp_path / "disk", tmp_path / "kept"
    disk.mkdir()
    mount_tmpfs_or_skip(disk)
    out = disk / "out"
    args = " ".join(f"'{a}'" for a in command(out, "output.checkpoint_wall_time=0"))
    script = (f"mount -t tmpfs -o size={size} sluice_test {disk} && {{ {args}; rc=$?; "
              f"cp -a {out} {kept}; exit $rc; }}")
    proc = subprocess.run(["unshare", "-r", "-m", "sh", "-c", script], capture_output=True, text=True,
                          env=ENV, timeout=300)
    assert proc.returncode == 3, proc.stderr
    assert "No space left on device" in proc.stderr, proc.stderr
    assert "sluice: run failed at step " in proc.stderr or "and no summary.json" in proc.stderr, proc.stderr
    if (kept / "diagnostics.csv").read_text():  # at 48k not even its header fitted
        rows = physics_rows(kept)  # asserts that no row is torn
        assert [int(r[0]) for r in rows] == list(range(1, len(rows) + 1))
    if (kept / "summary.json").exists():
        assert json.loads((kept / "summary.json").read_text())["status"] == "failed"
    assert not list(kept.glob("*.tmp")), list(kept.iterdir())


OPERATOR_SCENE = ROOT / "reports" / "tests" / "fuzz_seeds" / "operators.toml"


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_operator_check_with_exit_4(tmp_path, sig):
    """`sluice operators` keeps the contract of `sluice run`: exit 4, a summary with status
    "interrupted" and its cause, no particles.csv (nor a partial one)."""
    out = tmp_path / "out"
    args = [str(SLUICE), "operators", str(OPERATOR_SCENE), "--out", str(out), "--set", "numerics.dr=0.004"]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
    wait_for(lambda: (out / "resolved_scene.toml").exists(), proc)
    proc.send_signal(sig)
    stderr = proc.communicate(timeout=120)[1].decode()
    assert proc.returncode == 4, stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["command"] == "operators"
    assert summary["cause"].startswith(signal.Signals(sig).name + " ")
    assert f"sluice: interrupted ({signal.Signals(sig).name} " in stderr
    assert not (out / "particles.csv").exists() and not (out / "particles.csv.tmp").exists()
