"""Discovery and strict loading of V&V cases.

A case is a folder under verification/ or validation/ holding case.toml (its claim and its
expectations, as data: the [[expect]] tables of expect.py) and evaluate.py (which turns runs into
measured quantities; the harness judges them). Adding a case means adding
a folder; the harness never changes. A case file with an unknown key, a missing scene, a missing
evaluator or a reference file without a source header is reported as a broken case, and the rest
of the suite still runs.

Scenes are paths relative to the case folder (a case may run another case's scene, e.g.
"../poiseuille_periodic/channel.toml"). Reference files ([case] references) are looked up in the
case folder, then in reference_data/ and ../shared/reference_data/ of the repository; each must
open with '#' comment lines, one of them giving its source ("# SOURCE: ..."). Four optional tables
are the harness's own: [[expect]] (the checks, expect.py), [speed_accuracy] (target_error: the error the Pareto answer is asked for),
[drift] (band: relative move of a check's measurement against the release baseline that is
reported as a warning, default 0.1; bands: per-check bands by check name) and
[expected_failures] (check name = "reason": a known failure, reported as XFAIL and not failing the
report; the reason should name the issue that tracks it).
"""

from __future__ import annotations

import importlib.util
import tomllib
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from .expect import ExpectError, validate as validate_expect

TIERS = ("quick", "nightly", "release")
TIER_BUDGET_S = {"quick": 600.0, "nightly": 7200.0, "release": 28800.0}  # on the 2-core CI machine
CASE_KEYS = {"name", "kind", "claim", "scenes"}
OPTIONAL_CASE_KEYS = {"references"}
KINDS = {"verification", "validation"}
HARNESS_TABLES = {"speed_accuracy": {"target_error", "why"}, "drift": {"band", "bands"}}
EXPECT = "expect"  # [[expect]]: the checks as data (expect.py), judged by the harness
EXPECTED_FAILURES = "expected_failures"  # check name = reason; any check name is a key
REFERENCE_DIRS = ("reference_data", "../shared/reference_data")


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


def reference_path(folder: Path, name: str, where: str) -> Path:
    """The reference file `name` of the case in folder, checked for its source header."""
    root = folder.resolve().parents[1]
    candidates = [folder / name] + [root / d / name for d in REFERENCE_DIRS]
    path = next((c for c in candidates if c.is_file()), None)
    if path is None:
        raise CaseError(f"{where}: reference '{name}' not found in {folder}, "
                        f"{' or '.join(str(root / d) for d in REFERENCE_DIRS)}")
    header = []
    with path.open(encoding="utf-8", errors="replace") as f:
        for line in f:
            if not line.startswith("#"):
                break
            header.append(line.lstrip("#").strip().lower())
    if not any(h.startswith("source") for h in header):
        raise CaseError(f"{path}: a reference file must open with '#' comment lines giving its "
                        "source ('# SOURCE: ...'); none found")
    return path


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
    require_keys(meta, CASE_KEYS | OPTIONAL_CASE_KEYS, f"{path} [case]", required=CASE_KEYS)
    if meta["kind"] not in KINDS:
        raise CaseError(f"{path} [case]: kind = '{meta['kind']}' must be one of {sorted(KINDS)}")
    scenes = [folder / s for s in meta["scenes"]]
    for s in scenes:
        if not s.is_file():
            raise CaseError(f"{path} [case]: scene '{s.name}' does not exist in {s.parent}")
    for name in meta.get("references", []):
        reference_path(folder, name, f"{path} [case]")
    for table, keys in HARNESS_TABLES.items():
        if table in data:
            require_keys(data[table], keys, f"{path} [{table}]")
    for check, reason in data.get(EXPECTED_FAILURES, {}).items():
        if not (isinstance(reason, str) and reason.strip()):
            raise CaseError(f"{path} [{EXPECTED_FAILURES}]: '{check}' needs a reason (a non-empty string)")
    evaluator_path = folder / "evaluate.py"
    if not evaluator_path.is_file():
        raise CaseError(f"{path}: evaluate.py is missing beside it")
    spec = importlib.util.spec_from_file_location(f"sluice_case_{folder.name}", evaluator_path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if not hasattr(module, "evaluate") or not hasattr(module, "TABLES"):
        raise CaseError(f"{evaluator_path}: must define evaluate(case, ctx) and TABLES")
    require_keys(data, {"case", EXPECT, EXPECTED_FAILURES} | set(HARNESS_TABLES) | set(module.TABLES), str(path))
    if EXPECT in module.TABLES:
        raise CaseError(f"{evaluator_path}: TABLES names '{EXPECT}', the harness's: checks are [[expect]] tables")
    if EXPECT in data:
        try:
            validate_expect(data[EXPECT], str(path))
        except ExpectError as e:
            raise CaseError(str(e)) from e
    return Case(folder, meta["name"], meta["kind"], meta["claim"].strip(), scenes, data, module)
