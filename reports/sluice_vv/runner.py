"""Cached, parallel runs of the sluice executable.

A run is identified by the solver binary (its SHA-256, so a rebuild with other code is a new
version), the command, the scene file's text and the overrides. A completed run (summary.json with
status ok) is reused; a missing, failed or stale one runs again. Each run keeps its own folder, so
an interrupted suite resumes where it stopped.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence


@dataclass(frozen=True)
class RunRequest:
    command: str  # sluice subcommand, e.g. "operators"
    scene: Path
    overrides: tuple[str, ...] = ()


@dataclass
class RunResult:
    request: RunRequest
    folder: Path
    summary: dict = field(default_factory=dict)
    reused: bool = False
    stderr: str = ""

    @property
    def ok(self) -> bool:
        return self.summary.get("status") == "ok"


def _file_hash(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


class Runner:
    def __init__(self, sluice: Path, cache: Path, jobs: int) -> None:
        if not sluice.is_file():
            raise FileNotFoundError(f"sluice executable not found at {sluice}: build first")
        self.sluice = sluice
        self.cache = cache
        self.jobs = max(1, jobs)
        self.binary_hash = _file_hash(sluice)

    def key(self, request: RunRequest) -> str:
        h = hashlib.sha256()
        for part in (self.binary_hash, request.command, request.scene.read_text(), *request.overrides):
            h.update(part.encode())
            h.update(b"\0")
        return h.hexdigest()[:20]

    def run_one(self, request: RunRequest) -> RunResult:
        folder = self.cache / self.key(request)
        summary_path = folder / "summary.json"
        if summary_path.is_file():
            summary = json.loads(summary_path.read_text())
            if summary.get("status") == "ok":
                return RunResult(request, folder, summary, reused=True)
        if folder.exists():
            shutil.rmtree(folder)
        args = [str(self.sluice), request.command, str(request.scene), "--out", str(folder)]
        for o in request.overrides:
            args += ["--set", o]
        # Parallel runs share the cores: give each its share of OpenMP threads.
        env = dict(os.environ, OMP_NUM_THREADS=str(max(1, (os.cpu_count() or 1) // self.jobs)))
        proc = subprocess.run(args, capture_output=True, text=True, env=env)
        summary = json.loads(summary_path.read_text()) if summary_path.is_file() else {}
        if proc.returncode != 0 and summary.get("status") == "ok":
            summary["status"] = "failed"
        summary.setdefault("status", "failed")
        return RunResult(request, folder, summary, stderr=proc.stderr.strip())

    def run_all(self, requests: Sequence[RunRequest]) -> list[RunResult]:
        with ThreadPoolExecutor(max_workers=self.jobs) as pool:
            return list(pool.map(self.run_one, requests))
