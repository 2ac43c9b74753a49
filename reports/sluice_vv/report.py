"""Writers that turn verification case results into reviewable reports.

One run of the harness produces four views of the same verdicts: report.md for reading in a
repository, report.html as a single self-contained page (figures inlined, rendered from
templates/report.html.j2) that can be attached to a CI run, summary.json for tooling, and
junit.xml so CI systems show each check as a test.

Both reports lead with what needs a reader: the failures, the expected failures (XFAIL: listed in
a case's [expected_failures]), then the warnings (a tier over its time budget, drift against the
release baseline, an expected failure that passes). Then a contents table with one row per case,
and one section per case with its checks, figures and tables. Checks are listed by status (FAIL,
XFAIL, XPASS, PASS) and, within a status, the largest margin (Check.margin: how much of its band
a check uses) first. Warnings and expected failures do not fail the report.
"""

from __future__ import annotations

import base64
import json
import math
import mimetypes
import re
import shutil
import xml.etree.ElementTree as ET
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Sequence
from urllib.parse import quote

import jinja2
import markupsafe  # jinja2's own dependency

from .checks import STATUSES, Check

SCHEMA_VERSION = 2  # of summary.json; 1 (no schema_version key) had "expected" as text only


@dataclass(frozen=True)
class Figure:
    """A PNG already written by a case."""

    title: str
    path: Path


@dataclass(frozen=True)
class Table:
    title: str
    columns: list[str]
    rows: list[list]

    def __post_init__(self) -> None:
        # Fail in the case that built the table, not later while rendering it.
        for i, row in enumerate(self.rows):
            if len(row) != len(self.columns):
                raise ValueError(
                    f"table {self.title!r}: row {i} has {len(row)} cells, "
                    f"expected {len(self.columns)}"
                )


@dataclass(frozen=True)
class CaseResult:
    """Everything one case reports; cost is e.g. {"wall_time_s": .., "particles": .., "runs": ..}."""

    name: str
    kind: str
    claim: str
    checks: list[Check]
    figures: list[Figure] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    cost: dict = field(default_factory=dict)
    samples: list = field(default_factory=list)  # speed_accuracy.Sample per run, for error vs cost
    drift: dict = field(default_factory=dict)  # the case file's [drift] table
    measured: dict = field(default_factory=dict)  # quantity -> value, judged by the case's [[expect]]


@dataclass(frozen=True)
class Header:
    version: str
    compiler: str
    build_type: str
    machine: str
    date: str
    tier: str
    total_wall_time_s: float
    tier_budget_s: float = math.nan


@dataclass(frozen=True)
class ReportWarning:
    """A finding that does not fail the report; case and check say what it is about (None: the
    whole run, e.g. the tier budget), so junit.xml can attach it where it belongs."""

    text: str
    case: str | None = None
    check: str | None = None

    def __str__(self) -> str:
        return self.text


def fmt(value: Any) -> str:
    """Table cell text: floats to 4 significant digits, counts and text unchanged."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, int) or (hasattr(value, "dtype") and value.dtype.kind in "iu"):
        return str(int(value))
    if isinstance(value, float) or (hasattr(value, "dtype") and value.dtype.kind == "f"):
        value = float(value)
        return "NaN" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def fmt_margin(margin: float | None) -> str:
    """'88 %' for 0.88; '-' for a check without a band."""
    if margin is None:
        return "-"
    return "inf" if math.isinf(margin) else f"{100 * margin:.0f} %"


def is_number(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    return isinstance(value, (int, float)) or (hasattr(value, "dtype") and value.dtype.kind in "iuf")


_STATUS_RANK = {s: i for i, s in enumerate(STATUSES)}


def ordered(checks: Sequence[Check]) -> list[Check]:
    """FAIL, XFAIL, XPASS, PASS; within a status the largest margin first, checks without one last,
    ties in their given order."""
    def key(c: Check) -> tuple[int, float]:
        return _STATUS_RANK[c.status], -c.margin if c.margin is not None else math.inf
    return sorted(checks, key=key)


def all_warnings(cases: Sequence[CaseResult], warnings: Sequence[str | ReportWarning] = ()) -> list[ReportWarning]:
    """The given warnings (plain text applies to the whole run), then one per XPASS check."""
    out = [w if isinstance(w, ReportWarning) else ReportWarning(str(w)) for w in warnings]
    out += [ReportWarning(f"{c.case} / {c.name} passes but is listed in [expected_failures] "
                          f"({c.expected_failure}): take it off the list", c.case, c.name)
            for case in cases for c in case.checks if c.status == "XPASS"]
    return out


def _json_safe(value: Any) -> Any:
    """Strict-JSON version of value: non-finite floats become null, numpy scalars plain."""
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "item") and hasattr(value, "dtype"):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


_XML_ILLEGAL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f]")


def _xml_text(value: Any) -> str:
    # ElementTree escapes markup but happily writes control characters that make XML invalid.
    return _XML_ILLEGAL.sub("", str(value))


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "case"


def _place_figures(out_dir: Path, cases: Sequence[CaseResult]) -> dict[int, str | None]:
    """Map id(figure) to a path relative to out_dir, copying outside figures into figures/.

    None marks a figure whose file does not exist; the report says so instead of crashing.
    """
    placed: dict[int, str | None] = {}
    used: set[str] = set()
    out_resolved = out_dir.resolve()
    for case in cases:
        for fig in case.figures:
            src = Path(fig.path)
            if not src.is_file():
                placed[id(fig)] = None
                continue
            src_resolved = src.resolve()
            if src_resolved.is_relative_to(out_resolved):
                placed[id(fig)] = src_resolved.relative_to(out_resolved).as_posix()
                continue
            # Prefix with the case name so equally named figures of different cases don't collide.
            stem, suffix = f"{_slug(case.name)}_{src.stem}", src.suffix
            name, n = f"{stem}{suffix}", 1
            while name in used:
                n += 1
                name = f"{stem}_{n}{suffix}"
            used.add(name)
            (out_dir / "figures").mkdir(exist_ok=True)
            shutil.copyfile(src, out_dir / "figures" / name)
            placed[id(fig)] = f"figures/{name}"
    return placed


@dataclass(frozen=True)
class Cell:
    """One rendered cell: numeric cells are right-aligned; bar draws a margin's share of its cell
    (full and red above 1: failing)."""

    text: str
    numeric: bool = False
    status: str = ""
    href: str = ""
    bar: float | None = None

    @property
    def classes(self) -> str:
        margin = "" if self.bar is None else "margin over" if self.bar > 1 else "margin"
        return " ".join(c for c in ("num" if self.numeric else "", self.status.lower(), margin) if c)


@dataclass(frozen=True)
class Grid:
    """A table ready for either report: numeric[i] right-aligns column i's header."""

    columns: list[str]
    numeric: list[bool]
    rows: list[list[Cell]]


def _value_grid(columns: Sequence[str], rows: Sequence[Sequence[Any]]) -> Grid:
    """A case's table: a column is numeric, so right-aligned, when its values are numbers (None
    allowed); a column that mixes numbers and text stays left-aligned throughout."""
    numeric = [any(is_number(r[i]) for r in rows) and all(is_number(r[i]) or r[i] is None for r in rows)
               for i in range(len(columns))]
    cells = [[Cell(fmt(v), numeric[i]) for i, v in enumerate(row)] for row in rows]
    return Grid(list(columns), numeric, cells)


def case_id(name: str) -> str:
    return f"case-{_slug(name)}"


def _check_grid(checks: Sequence[Check], with_case: bool) -> Grid:
    columns = (["case"] if with_case else []) + ["check", "status", "measured", "expected", "margin", "detail"]
    rows = []
    for c in ordered(checks):
        known = None if c.expected_failure is None else f"expected failure: {c.expected_failure}"
        detail = "; ".join(text for text in (known, c.detail) if text)
        row = [Cell(c.case, href=f"#{case_id(c.case)}")] if with_case else []
        row += [Cell(c.name), Cell(c.status, status=c.status), Cell(fmt(c.measured), numeric=True),
                Cell(c.expected), Cell(fmt_margin(c.margin), numeric=True, bar=c.margin), Cell(detail)]
        rows.append(row)
    numeric = [name in ("measured", "margin") for name in columns]
    return Grid(columns, numeric, rows)


def _case_status(case: CaseResult) -> str:
    return min((c.status for c in case.checks), key=_STATUS_RANK.__getitem__, default="PASS")


def _contents_grid(cases: Sequence[CaseResult]) -> Grid:
    columns = ["case", "kind", "status", "checks", "failed", "expected failures", "largest margin",
               "wall time (s)"]
    rows = []
    for case in cases:
        margins = [c.margin for c in case.checks if c.margin is not None]
        status = _case_status(case)
        largest = max(margins, default=None)
        rows.append([Cell(case.name, href=f"#{case_id(case.name)}"), Cell(case.kind), Cell(status, status=status),
                     Cell(str(len(case.checks)), True), Cell(str(sum(c.status == "FAIL" for c in case.checks)), True),
                     Cell(str(sum(c.status == "XFAIL" for c in case.checks)), True),
                     Cell(fmt_margin(largest), True, bar=largest),
                     Cell(fmt(case.cost.get("wall_time_s")), True)])
    return Grid(columns, [False, False, False, True, True, True, True, True], rows)


def _header_grid(header: Header) -> Grid:
    return _value_grid(["field", "value"], [[k, v] for k, v in asdict(header).items()])


def _counts(cases: Sequence[CaseResult]) -> dict[str, int]:
    statuses = [c.status for case in cases for c in case.checks]
    return {"n_checks": len(statuses), "n_failed": statuses.count("FAIL"),
            "n_expected_failures": statuses.count("XFAIL"), "n_unexpected_passes": statuses.count("XPASS")}


def _cost_text(cost: dict) -> str:
    return ", ".join(f"{k} = {fmt(v)}" for k, v in cost.items())


def _md_cell(text: str, href: str = "") -> str:
    text = text.replace("|", "\\|").replace("\n", " ")
    return f"[{text}]({href})" if href else text


def _md_grid(g: Grid) -> list[str]:
    lines = ["| " + " | ".join(_md_cell(c) for c in g.columns) + " |"]
    lines.append("|" + "".join("---:|" if n else "---|" for n in g.numeric))
    lines += ["| " + " | ".join(_md_cell(c.text, c.href) for c in row) + " |" for row in g.rows]
    return lines


def _write_markdown(path: Path, header: Header, cases: Sequence[CaseResult], placed: dict[int, str | None],
                    warnings: Sequence[ReportWarning]) -> None:
    counts = _counts(cases)
    all_checks = [c for case in cases for c in case.checks]
    lines = ["# Sluice verification & validation report", ""]
    lines += _md_grid(_header_grid(header))
    lines += ["", f"**{counts['n_checks']} checks, {counts['n_failed']} failed, {counts['n_expected_failures']} "
              f"expected failures, {len(warnings)} warnings**", ""]
    for title, status in (("Failures", "FAIL"), ("Expected failures", "XFAIL")):
        chosen = [c for c in all_checks if c.status == status]
        if chosen:
            lines += [f"## {title} ({len(chosen)})", ""] + _md_grid(_check_grid(chosen, with_case=True)) + [""]
    if warnings:
        lines += [f"## Warnings ({len(warnings)})", ""] + [f"- **WARNING** {w.text}" for w in warnings] + [""]
    lines += ["## Contents", ""] + _md_grid(_contents_grid(cases))
    for case in cases:
        lines += ["", f'<a id="{case_id(case.name)}"></a>', "", f"## {case.name}", "",
                  f"*Kind:* {case.kind}", "", f"*Claim:* {case.claim}"]
        if case.cost:
            lines += ["", f"*Cost:* {_cost_text(case.cost)}"]
        lines += ["", "### Checks", ""] + _md_grid(_check_grid(case.checks, with_case=False))
        for fig in case.figures:
            rel = placed[id(fig)]
            if rel is None:
                lines += ["", f"*Figure missing: {fig.title} ({Path(fig.path).name})*"]
            else:
                alt = fig.title.replace("[", "(").replace("]", ")")
                lines += ["", f"![{alt}]({quote(rel)})"]
        for table in case.tables:
            lines += ["", f"### {table.title}", ""] + _md_grid(_value_grid(table.columns, table.rows))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


_CSS = """
body { font-family: sans-serif; max-width: 80em; margin: 2em auto; padding: 0 1em; color: #222; }
.scroll { overflow-x: auto; margin: 1em 0; }
table { border-collapse: collapse; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #eee; }
th.num, td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.margin { background: linear-gradient(to right, #bbdefb var(--m), transparent var(--m)); }
td.margin.over { background: #ef9a9a; }
.pass { color: #fff; background: #2e7d32; font-weight: bold; }
.fail { color: #fff; background: #c62828; font-weight: bold; }
.xfail { color: #fff; background: #6a1b9a; font-weight: bold; }
.xpass, .warn { color: #000; background: #ffb300; font-weight: bold; }
nav.case-contents a { margin-right: 1.2em; }
img { max-width: 100%; }
"""

_TEMPLATES = jinja2.Environment(
    loader=jinja2.FileSystemLoader(Path(__file__).resolve().parent / "templates"),
    autoescape=True, undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
)


def _data_uri(path: Path) -> str:
    mime = mimetypes.guess_type(path.name)[0] or "image/png"
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def _html_case(case: CaseResult) -> dict:
    cid = case_id(case.name)
    figures = [{"id": f"{cid}-figure-{i}", "title": fig.title, "file": Path(fig.path).name,
                "src": _data_uri(Path(fig.path)) if Path(fig.path).is_file() else None}
               for i, fig in enumerate(case.figures, 1)]
    tables = [{"id": f"{cid}-table-{i}", "title": t.title, "grid": _value_grid(t.columns, t.rows)}
              for i, t in enumerate(case.tables, 1)]
    entries = [{"id": f"{cid}-checks", "title": f"Checks ({len(case.checks)})"}]
    entries += [{"id": f["id"], "title": f"Figure: {f['title']}"} for f in figures]
    entries += [{"id": t["id"], "title": t["title"]} for t in tables]
    return {"id": cid, "name": case.name, "kind": case.kind, "claim": case.claim,
            "cost": _cost_text(case.cost), "checks": _check_grid(case.checks, with_case=False),
            "figures": figures, "tables": tables, "entries": entries}


def _write_html(path: Path, header: Header, cases: Sequence[CaseResult], warnings: Sequence[ReportWarning]) -> None:
    all_checks = [c for case in cases for c in case.checks]
    page = _TEMPLATES.get_template("report.html.j2").render(
        title="Sluice verification & validation report", css=markupsafe.Markup(_CSS),
        header=_header_grid(header), totals=_counts(cases),
        failures=_check_grid([c for c in all_checks if c.status == "FAIL"], with_case=True),
        expected_failures=_check_grid([c for c in all_checks if c.status == "XFAIL"], with_case=True),
        warnings=[w.text for w in warnings], contents=_contents_grid(cases),
        cases=[_html_case(case) for case in cases],
    )
    path.write_text(page, encoding="utf-8")


def _expectation(c: Check) -> dict | None:
    e = c.expectation
    return None if e is None else {"operator": e.operator, "value": e.value, "unit": e.unit}


def summary_dict(header: Header, cases: Sequence[CaseResult], warnings: Sequence[str | ReportWarning] = ()) -> dict:
    """What summary.json holds (strict JSON: NaN and an infinite margin as null).

    Schema version 2: each check has status (FAIL, XFAIL, XPASS, PASS), pass (the comparison held),
    expected ({"operator": ">=" | "<=" | "within", "value": number or [low, high], "unit": text or
    null}, or null for a check without a bound), expected_text, margin and expected_failure (the
    reason, or null); warnings are {"text", "case", "check"}.
    """
    summary = {
        "schema_version": SCHEMA_VERSION,
        "header": asdict(header),
        **_counts(cases),
        "warnings": [asdict(w) for w in all_warnings(cases, warnings)],
        "checks": [
            {"case": c.case, "name": c.name, "status": c.status, "pass": bool(c.passed), "measured": c.measured,
             "expected": _expectation(c), "expected_text": c.expected, "margin": c.margin,
             "expected_failure": c.expected_failure, "detail": c.detail}
            for case in cases for c in case.checks
        ],
        "cases": [
            {"name": case.name, "kind": case.kind, "claim": case.claim, "status": _case_status(case),
             "passed": all(c.status != "FAIL" for c in case.checks), "cost": case.cost}
            for case in cases
        ],
    }
    return _json_safe(summary)


def _write_json(path: Path, header: Header, cases: Sequence[CaseResult], warnings: Sequence[ReportWarning]) -> None:
    summary = summary_dict(header, cases, warnings)
    # allow_nan=False guarantees strict JSON; _json_safe has already mapped NaN to null.
    path.write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n", encoding="utf-8")


def _properties(parent: ET.Element, items: Sequence[tuple[str, str]]) -> None:
    if items:
        props = ET.SubElement(parent, "properties")
        for name, value in items:
            ET.SubElement(props, "property", name=name, value=_xml_text(value))


def _write_junit(path: Path, cases: Sequence[CaseResult], warnings: Sequence[ReportWarning]) -> None:
    """One testsuite per case, one testcase per check. The checks of a case share its runs, so each
    testcase's time is an equal share of the case's wall time (the suite's time is their sum).
    Warnings are <property name="warning"> of the testcase of their check, else of the testsuite of
    their case; a warning about the whole run is on every testsuite. XFAIL is <skipped>."""
    counts = _counts(cases)
    root = ET.Element("testsuites", name="sluice_vv", tests=str(counts["n_checks"]),
                      failures=str(counts["n_failed"]))
    for case in cases:
        wall = case.cost.get("wall_time_s")
        wall = float(wall) if is_number(wall) and math.isfinite(wall) else 0.0
        suite = ET.SubElement(
            root, "testsuite", name=_xml_text(case.name), tests=str(len(case.checks)),
            failures=str(sum(c.status == "FAIL" for c in case.checks)), errors="0",
            skipped=str(sum(c.status == "XFAIL" for c in case.checks)), time=f"{wall:.3f}",
        )
        _properties(suite, [("warning", w.text) for w in warnings
                            if w.check is None and w.case in (None, case.name)])
        share = wall / len(case.checks) if case.checks else 0.0
        for c in case.checks:
            tc = ET.SubElement(suite, "testcase", classname=_xml_text(case.name), name=_xml_text(c.name),
                               time=f"{share:.3f}")
            props = [("warning", w.text) for w in warnings if w.case == case.name and w.check == c.name]
            if c.margin is not None:
                props.insert(0, ("margin", f"{c.margin:.4g}"))
            _properties(tc, props)
            message = f"measured {fmt(c.measured)}, expected {c.expected}"
            if c.status == "FAIL":
                failure = ET.SubElement(tc, "failure", message=_xml_text(message))
                failure.text = _xml_text(c.detail or message)
            elif c.status == "XFAIL":
                ET.SubElement(tc, "skipped", type="expected failure",
                              message=_xml_text(f"expected failure ({c.expected_failure}): {message}"))
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)


def write_report(
    out_dir: Path | str, header: Header, cases: Sequence[CaseResult], warnings: Sequence[str | ReportWarning] = ()
) -> dict:
    """Write report.md, report.html, summary.json and junit.xml into out_dir.

    Returns the counts ({"n_checks", "n_failed", "n_expected_failures", "n_unexpected_passes"})
    and "warnings": the given ones and those the report adds (ReportWarning).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    every_warning = all_warnings(cases, warnings)
    placed = _place_figures(out, cases)
    _write_markdown(out / "report.md", header, cases, placed, every_warning)
    _write_html(out / "report.html", header, cases, every_warning)
    _write_json(out / "summary.json", header, cases, warnings)
    _write_junit(out / "junit.xml", cases, every_warning)
    return {**_counts(cases), "warnings": every_warning}
