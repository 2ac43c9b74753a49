"""Discovery and strict loading of V&V cases.

A case is a folder under verification/ or validation/ holding case.toml (its claim and its
expectations, as data) and evaluate.py (which turns runs into checks). Adding a case means adding
a folder; the harness never changes. A case file with an unknown key, a missing scene or a missing
evaluator is reported as a broken case, and the rest of the suite still runs.
"""

from __future__ import annotations

import importlib.util
import tomllib
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

TIERS = ("quick", "nightly", "release")
CASE_KEYS = {"name", "kind", "claim", "scenes"}
KINDS = {"verification", "validation"}


class CaseError(ValueError):
    """A case folder that cannot be collected; the message names the file and the key."""


@dataclass(frozen=True)
class Case:
    folder: Path
    name: str
    kind: str
    claim: str
    scenes: list[Path]
    data: dict[str, Any]  # the whole case.toml
    evaluator: ModuleType


def case_folders(root: Path) -> list[Path]:
    """Every folder with a case.toml under root/verification and root/validation, sorted."""
    folders: list[Path] = []
    for group in ("verification", "validation"):
        folders += sorted(p.parent for p in (root / group).glob("*/case.toml"))
    return folders


def require_keys(table: dict, allowed: set[str], where: str, required: set[str] = frozenset()) -> None:
    """Rejects unknown and missing keys of one table, naming the table's place in the file."""
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise CaseError(f"{where}: unknown key '{unknown[0]}' (known: {', '.join(sorted(allowed))})")
    missing = sorted(required - set(table))
    if missing:
        raise CaseError(f"{where}: key '{missing[0]}' is missing")


def load_case(folder: Path) -> Case:
    path = folder / "case.toml"
    try:
        with path.open("rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{path}: malformed TOML: {e}") from e
    if "case" not in data:
        raise CaseError(f"{path}: table [case] is missing")
    meta = data["case"]
    require_keys(meta, CASE_KEYS, f"{path} [case]", required=CASE_KEYS)
    if meta["kind"] not in KINDS:
        raise CaseError(f"{path} [case]: kind = '{meta['kind']}' must be one of {sorted(KINDS)}")
    scenes = [folder / s for s in meta["scenes"]]
    for s in scenes:
        if not s.is_file():
            raise CaseError(f"{path} [case]: scene '{s.name}' does not exist in {folder}")
    evaluator_path = folder / "evaluate.py"
    if not evaluator_path.is_file():
        raise CaseError(f"{path}: evaluate.py is missing beside it")
    spec = importlib.util.spec_from_file_location(f"sluice_case_{folder.name}", evaluator_path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if not hasattr(module, "evaluate") or not hasattr(module, "TABLES"):
        raise CaseError(f"{evaluator_path}: must define evaluate(case, ctx) and TABLES")
    require_keys(data, {"case"} | set(module.TABLES), str(path))
    return Case(folder, meta["name"], meta["kind"], meta["claim"].strip(), scenes, data, module)
