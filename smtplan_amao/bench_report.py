"""A study's records as a Markdown report (tables like the paper's) and a PAR10 plot.

Times are CPU seconds (the limit is a CPU limit). A run counts as solved only when our
validator accepted its plan (``status == "solved"``); PAR10 scores an unsolved run at
ten times its CPU limit. See :mod:`smtplan_amao.bench_compare` for plan quality, the
plot and the Original against Modified test.
"""

from __future__ import annotations

import statistics
from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from typing import Any

Record = dict[str, Any]
GRAVITY = {"nog": "NoG", "mcu": "MCU", "mcua": "MCUA"}


def solved(record: Record) -> bool:
    return record.get("status") == "solved"


def par10(record: Record) -> float:
    limit = float((record.get("limits") or {}).get("cpu_s", 300.0))
    return float(record.get("cpu_s") or 0.0) if solved(record) else 10.0 * limit


def variant(record: Record) -> str:
    """``Modified MCU 0.1``: formulation and gravity with its parameter."""
    p = record.get("params") or {}
    gravity = GRAVITY.get(str(p.get("gravity", "")), str(p.get("gravity", "")) or "?")
    param = p.get("speed_g") or p.get("accel_g") or ""
    formulation = str(p.get("formulation", "")).capitalize() or "?"
    return f"{formulation} {gravity} {param}".strip()


def planners(records: Iterable[Record]) -> list[str]:
    return list(dict.fromkeys(r["planner"] for r in records))


def by_planner(records: list[Record]) -> dict[str, list[Record]]:
    groups: dict[str, list[Record]] = defaultdict(list)
    for r in records:
        groups[r["planner"]].append(r)
    return groups


def markdown_table(header: list[str], rows: list[list[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _fmt(x: float | None, digits: int = 2) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


def _links(r: Record) -> Any:
    return (r.get("params") or {}).get("links", "?")


# -- tables -------------------------------------------------------------------------
def size_table(records: list[Record]) -> str:
    """Rows formulation x gravity variant, columns links: ``avg CPU s (percent solved)``."""
    cells: dict[tuple[str, Any], list[Record]] = defaultdict(list)
    for r in records:
        cells[(variant(r), _links(r))].append(r)
    sizes = sorted({k[1] for k in cells}, key=lambda x: (isinstance(x, str), x))
    rows = []
    for name in sorted({k[0] for k in cells}):
        row: list[Any] = [name]
        for size in sizes:
            runs = cells.get((name, size), [])
            times = [float(r.get("cpu_s") or 0) for r in runs if solved(r)]
            pct = 100 * len(times) / len(runs) if runs else 0
            mean = statistics.fmean(times) if times else None
            row.append(f"{_fmt(mean)} ({pct:.0f}%)" if runs else "")
        rows.append(row)
    return markdown_table(["formulation, gravity", *[f"{s} links" for s in sizes]], rows)


def coverage_table(records: list[Record]) -> str:
    """Per planner: claimed, validated (ours) and VAL-confirmed coverage, PAR10."""
    rows = []
    for name, runs in by_planner(records).items():
        claimed = sum(r.get("claimed") == "solved" for r in runs)
        ours = [r for r in runs if solved(r)]
        judged = [r for r in runs if (r.get("val") or {}).get("verdict") in ("valid", "invalid")]
        confirmed = sum(r["val"]["verdict"] == "valid" for r in judged)
        times = [float(r.get("cpu_s") or 0) for r in ours]
        rows.append(
            [
                f"`{name}`",
                len(runs),
                claimed,
                f"{len(ours)} ({100 * len(ours) / len(runs):.1f}%)",
                f"{confirmed} of {len(judged)} judged",
                _fmt(statistics.fmean(par10(r) for r in runs)),
                _fmt(statistics.median(times) if times else None),
            ]
        )
    header = [
        "planner",
        "runs",
        "claimed solved",
        "validated (ours)",
        "VAL-confirmed",
        "PAR10 (s)",
        "median CPU s (solved)",
    ]
    return markdown_table(header, rows)


def status_table(records: list[Record]) -> str:
    """How every run ended, per planner."""
    counts = {name: defaultdict(int) for name in planners(records)}
    for r in records:
        counts[r["planner"]][r.get("status", "?")] += 1
    statuses = sorted({s for c in counts.values() for s in c})
    rows = [[f"`{n}`", *[c.get(s, 0) for s in statuses]] for n, c in counts.items()]
    return markdown_table(["planner", *statuses], rows)


def disagreement_table(records: list[Record]) -> str:
    """Claimed plans our validator rejects, and plans where VAL and ours disagree."""
    rows = []
    for r in records:
        ours = (r.get("ours") or {}).get("verdict")
        val = (r.get("val") or {}).get("verdict")
        if r.get("claimed") == "solved" and ours != "valid":
            rows.append(
                [
                    f"`{r['planner']}`",
                    r["problem"],
                    "claimed solved",
                    ours,
                    val or "–",
                    (r.get("ours") or {}).get("reason", ""),
                ]
            )
        elif ours in ("valid", "invalid") and val in ("valid", "invalid") and ours != val:
            rows.append(
                [
                    f"`{r['planner']}`",
                    r["problem"],
                    "ours vs VAL",
                    ours,
                    val,
                    (r.get("val") or {}).get("reason", ""),
                ]
            )
    if not rows:
        return "None."
    header = ["planner", "problem", "what", "ours", "VAL", "reason"]
    return markdown_table(header, [[_cell(c) for c in row] for row in rows])


def val_cannot_judge(records: list[Record]) -> str:
    reasons: dict[str, int] = defaultdict(int)
    for r in records:
        if (r.get("val") or {}).get("verdict") == "cannot-judge":
            reasons[r["val"].get("reason", "")[:120]] += 1
    if not reasons:
        return "None."
    rows = sorted(([_cell(k), v] for k, v in reasons.items()), key=lambda x: -x[1])
    return markdown_table(["VAL's reason", "plans"], rows)


def _cell(value: Any) -> str:
    return str(value).replace("|", "/").replace("\n", " ")


# -- the report ---------------------------------------------------------------------
def report_text(records: list[Record], title: str = "Study", plot: str | None = None) -> str:
    from .bench_compare import quality_section, wilcoxon_section

    parts = [
        f"# {title}",
        "",
        _limits_line(records),
        "",
        "## Coverage and PAR10",
        "",
        coverage_table(records),
        "",
        "### How the runs ended",
        "",
        status_table(records),
    ]
    for name, runs in by_planner(records).items():
        parts += [
            "",
            f"## `{name}`: average CPU s of solved runs (percent solved)",
            "",
            size_table(runs),
        ]
    parts += ["", "## Plan quality on problems every planner solved", "", quality_section(records)]
    if plot:
        parts += ["", "## PAR10 per size", "", f"![PAR10 per number of links]({plot})"]
    parts += [
        "",
        "## Original against Modified (Wilcoxon signed-rank, PAR10)",
        "",
        wilcoxon_section(records),
        "",
        "## Disagreements",
        "",
        disagreement_table(records),
        "",
        "## Plans VAL cannot judge",
        "",
        val_cannot_judge(records),
        "",
    ]
    return "\n".join(parts)


def common_problems(records: list[Record]) -> tuple[list[Record], int]:
    """The runs on problems that every planner ran, and how many runs were left out:
    coverage and PAR10 compare planners only on the same problems."""
    groups = by_planner(records)
    shared = set.intersection(*({r["problem"] for r in runs} for runs in groups.values()))
    kept = [r for r in records if r["problem"] in shared]
    return kept, len(records) - len(kept)


def _limits_line(records: list[Record]) -> str:
    limits = {tuple(sorted((r.get("limits") or {}).items())) for r in records}
    shown = "; ".join(", ".join(f"{k} {v}" for k, v in sorted(dict(lim).items())) for lim in limits)
    return f"{len(records)} runs, {len(planners(records))} planners; limits per run: {shown}."


def write_report(records: list[Record], out: Path, title: str = "Study", note: str = "") -> Path:
    """``report.md`` and ``par10.png`` in ``out``; the path of the report."""
    from .bench_compare import plot_par10

    out.mkdir(parents=True, exist_ok=True)
    plot = plot_par10(records, out / "par10.png")
    path = out / "report.md"
    text = report_text(records, title, plot.name if plot else None)
    if note:
        head, _, rest = text.partition("\n\n")
        text = f"{head}\n\n{note}\n\n{rest}"
    path.write_text(text, encoding="utf-8")
    return path
