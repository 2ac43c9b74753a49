"""The fully resolved scene a run wrote beside its output (resolved_scene.toml, every default filled
in): the one source of a case's physical constants (rho, nu, g, the geometry), so that no evaluate.py
keeps a copy of its scene's numbers."""

from __future__ import annotations

import tomllib
from typing import Any


def resolved(run) -> dict[str, Any]:
    """The resolved scene of one RunResult."""
    with (run.folder / "resolved_scene.toml").open("rb") as f:
        return tomllib.load(f)


def boundary(scene: dict[str, Any], name: str) -> list[list[float]]:
    """The points of the [[boundary]] called name; KeyError naming the boundaries there are."""
    for b in scene.get("boundary", []):
        if b["name"] == name:
            return b["points"]
    raise KeyError(f"no boundary '{name}' in the resolved scene ({', '.join(b['name'] for b in scene.get('boundary', []))})")
