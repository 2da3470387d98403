"""Encoding presets side by side: coverage, PAR10, time per bound, formula size.

Every preset is compared with a baseline (``default`` when it was run): which switches
differ, the change in coverage, the PAR10 ratio and the formula-size ratio. Formula
sizes are compared at the same bound on the same problem (the largest bound that every
preset reached there), so that a preset that stops earlier is not made to look smaller.
"""

from __future__ import annotations

import statistics
from collections import defaultdict
from dataclasses import asdict
from typing import Any

from .bench_report import Record, _fmt, by_planner, markdown_table, par10, solved

PREFIX = "smtplan:"


def preset_of(planner: str) -> str:
    return planner.removeprefix(PREFIX)


def switches(preset: str) -> dict[str, Any]:
    """The switches of a preset; of a portfolio (``A,B`` or a portfolio's name), those
    of each member."""
    from .encoding_config import get_preset, member_names

    names = member_names(preset)
    if names != [preset]:
        return {"portfolio": {name: switches(name) for name in names}}
    values = asdict(get_preset(preset))
    return {k: v for k, v in values.items() if k not in ("name", "description")}


def recorded_switches(records: list[Record]) -> dict[str, dict[str, Any]]:
    """Per preset, the switches its runs recorded (studies before 2026-12-13: none)."""
    out: dict[str, dict[str, Any]] = {}
    for r in records:
        if r.get("kind") == "smtplan" and isinstance(r.get("switches"), dict):
            out.setdefault(preset_of(r["planner"]), r["switches"])
    return out


def changed(preset: str, baseline: str, recorded: dict[str, dict[str, Any]] | None = None) -> str:
    """The switches of ``preset`` that differ from ``baseline``: as the study recorded
    them, else as the presets in ``encodings/`` are today."""
    recorded = recorded or {}
    try:
        mine = recorded.get(preset) or switches(preset)
        base = recorded.get(baseline) or switches(baseline)
    except Exception:  # noqa: BLE001 - a preset removed since the study ran
        return "?"
    diff = [f"{k} = {mine[k]}" for k in mine if mine[k] != base.get(k)]
    return ", ".join(diff) or "(none)"


def bound_seconds(runs: list[Record]) -> float | None:
    """Mean encode + solve seconds per bound over all bounds of all runs."""
    times = [
        b.get("encode_s", 0) + b.get("solve_s", 0) for r in runs for b in r.get("bounds") or []
    ]
    return statistics.fmean(times) if times else None


def common_sizes(records: list[Record]) -> dict[str, tuple[float, float] | None]:
    """planner -> mean (variables, assertions) at each problem's common bound."""
    per_problem: dict[str, dict[str, dict[int, dict]]] = defaultdict(dict)
    for r in records:
        per_problem[r["problem"]][r["planner"]] = {b["bound"]: b for b in r.get("bounds") or []}
    names = list(by_planner(records))
    sizes: dict[str, list[tuple[int, int]]] = defaultdict(list)
    for runs in per_problem.values():
        if len(runs) < len(names) or not all(runs.values()):
            continue
        ref = min(max(bounds) for bounds in runs.values())
        for name, bounds in runs.items():
            if ref in bounds and bounds[ref].get("variables"):
                sizes[name].append((bounds[ref]["variables"], bounds[ref]["assertions"]))
    return {n: _mean_pair(sizes.get(n, [])) for n in names}


def _mean_pair(pairs: list[tuple[int, int]]) -> tuple[float, float] | None:
    if not pairs:
        return None
    return statistics.fmean(p[0] for p in pairs), statistics.fmean(p[1] for p in pairs)


def summary(records: list[Record]) -> dict[str, dict[str, Any]]:
    sizes = common_sizes(records)
    table = {}
    for name, runs in by_planner(records).items():
        table[name] = {
            "runs": len(runs),
            "solved": sum(solved(r) for r in runs),
            "par10": statistics.fmean(par10(r) for r in runs),
            "per_bound": bound_seconds(runs),
            "size": sizes.get(name),
        }
    return table


def ablation_text(records: list[Record], baseline: str = "default") -> str:
    """The ablation report in Markdown."""
    table = summary(records)
    base = PREFIX + baseline if PREFIX + baseline in table else next(iter(table), None)
    if base is None:
        return "# Ablation\n\nNo runs.\n"
    ref = table[base]
    recorded = recorded_switches(records)
    rows = [_row(name, values, ref, preset_of(base), recorded) for name, values in table.items()]
    header = [
        "preset",
        "switches vs baseline",
        "solved",
        "Δ solved",
        "PAR10 (s)",
        "PAR10 ratio",
        "s per bound",
        "variables / assertions",
        "size ratio",
    ]
    return "\n".join(
        [
            "# Ablation of encoding switches",
            "",
            f"Baseline: `{preset_of(base)}`; {len(records)} runs.",
            "",
            markdown_table(header, rows),
            "",
            "## Which switch matters",
            "",
            *verdicts(table, base, recorded),
            "",
        ]
    )


def _row(
    name: str,
    v: dict[str, Any],
    ref: dict[str, Any],
    baseline: str,
    recorded: dict[str, dict[str, Any]],
) -> list[Any]:
    size, ref_size = v["size"], ref["size"]
    ratio = size[1] / ref_size[1] if size and ref_size and ref_size[1] else None
    shown = f"{size[0]:.0f} / {size[1]:.0f}" if size else "–"
    return [
        f"`{preset_of(name)}`",
        changed(preset_of(name), baseline, recorded),
        f"{v['solved']} of {v['runs']}",
        f"{v['solved'] - ref['solved']:+d}",
        _fmt(v["par10"]),
        _fmt(v["par10"] / ref["par10"] if ref["par10"] else None),
        _fmt(v["per_bound"], 3),
        shown,
        _fmt(ratio),
    ]


def verdicts(
    table: dict[str, dict[str, Any]], base: str, recorded: dict[str, dict[str, Any]] | None = None
) -> list[str]:
    """One sentence per preset, the biggest effect first."""
    ref = table[base]
    others = [(n, v) for n, v in table.items() if n != base]
    if not others:
        return ["Only the baseline was run."]
    others.sort(
        key=lambda nv: (
            -abs(nv[1]["solved"] - ref["solved"]),
            -abs(_log_ratio(nv[1]["par10"], ref["par10"])),
        )
    )
    lines = []
    for name, v in others:
        ratio = v["par10"] / ref["par10"] if ref["par10"] else float("nan")
        lines.append(
            f"- `{preset_of(name)}` ({changed(preset_of(name), preset_of(base), recorded)}): "
            f"{v['solved'] - ref['solved']:+d} solved, PAR10 x{ratio:.2f}."
        )
    top, top_v = others[0]
    lines.insert(
        0,
        f"The switch that matters most here: `{preset_of(top)}` "
        f"({top_v['solved'] - ref['solved']:+d} solved, PAR10 x"
        f"{top_v['par10'] / ref['par10']:.2f} against `{preset_of(base)}`).\n",
    )
    return lines


def _log_ratio(a: float, b: float) -> float:
    import math

    return math.log(a / b) if a > 0 and b > 0 else 0.0
