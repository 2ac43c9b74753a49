"""ladder_result: the levels table of a ladder case, its local orders beside the quantities an order
check judges, and its samples, from the measured Ladders alone."""

from __future__ import annotations

from pathlib import Path

import pytest

from sluice_vv.expect import Ladder
from sluice_vv.ladder import ladder_result
from sluice_vv.runner import RunRequest, RunResult


class FakeCase:
    name, kind, claim = "ladder", "verification", "x"
    data = {"expect": [{"quantity": "error", "order": 1.0, "tolerance": 0.1, "kind": "derived", "reason": "r"}]}


def run(particles: int) -> RunResult:
    cost = {"wall_time_s": 1.0, "cpu_time_s": 1.0, "peak_memory_mib": 10.0, "particle_steps": 100.0}
    return RunResult(RunRequest("run", Path("scene.toml")), Path("."), {"status": "ok", "n_particles": particles,
                                                                        "n_steps": 10}, cost=cost)


def test_levels_table_with_the_local_order_of_the_judged_quantity() -> None:
    dr = [0.1, 0.05]
    measured = {"error": Ladder(dr, [0.4, 0.1]), "speed": Ladder(dr, [1.0, 1.0]), "labelled": {"a": 1.0}}
    result = ladder_result(FakeCase(), dr, [run(10), run(40)], measured, [], "error")
    (table,) = result.tables
    assert table.columns[:6] == ["dr", "particles", "steps", "error", "local order", "speed"]
    assert table.rows[0][:6] == [0.1, 10, 10, 0.4, None, 1.0]
    assert table.rows[1][4] == pytest.approx(2.0)
    assert [s.error for s in result.samples] == [0.4, 0.1]
    assert result.checks == [] and result.measured is measured
