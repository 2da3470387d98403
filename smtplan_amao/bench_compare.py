"""Comparisons across planners and formulations: plan quality, PAR10 plot, Wilcoxon."""

from __future__ import annotations

import statistics
from collections import defaultdict
from pathlib import Path

from .bench_report import (
    Record,
    _fmt,
    _links,
    by_planner,
    markdown_table,
    par10,
    planners,
    solved,
)
from .errors import UnsupportedFeature

MAX_QUALITY_ROWS = 60


def quality_section(records: list[Record]) -> str:
    """Mean actions and makespan per planner on the commonly solved problems, then a sample."""
    names = planners(records)
    plans: dict[str, dict[str, Record]] = defaultdict(dict)
    for r in records:
        if solved(r):
            plans[r["problem"]][r["planner"]] = r
    common = sorted(p for p, runs in plans.items() if len(runs) == len(names))
    if len(names) < 2 or not common:
        return "No problem solved by every planner." if len(names) > 1 else "One planner only."
    summary = [
        [
            f"`{n}`",
            _fmt(statistics.fmean(plans[p][n]["plan_length"] for p in common), 1),
            _fmt(statistics.fmean(plans[p][n]["makespan_float"] for p in common)),
        ]
        for n in names
    ]
    text = f"{len(common)} problems.\n\n" + markdown_table(
        ["planner", "mean actions", "mean makespan"], summary
    )
    header = ["problem", *[f"`{n}` actions / makespan" for n in names]]
    rows = [
        [p, *[f"{plans[p][n]['plan_length']} / {plans[p][n]['makespan']}" for n in names]]
        for p in common[:MAX_QUALITY_ROWS]
    ]
    more = (
        f"\n\n({len(common) - MAX_QUALITY_ROWS} more not shown)"
        if len(common) > MAX_QUALITY_ROWS
        else ""
    )
    return text + "\n\n" + markdown_table(header, rows) + more


def par10_by_size(records: list[Record]) -> dict[str, dict[int, float]]:
    """planner -> links -> mean PAR10."""
    table: dict[str, dict[int, list[float]]] = defaultdict(lambda: defaultdict(list))
    for r in records:
        links = _links(r)
        if isinstance(links, int):
            table[r["planner"]][links].append(par10(r))
    return {n: {k: statistics.fmean(v) for k, v in sorted(s.items())} for n, s in table.items()}


def plot_par10(records: list[Record], path: Path) -> Path | None:
    """PAR10 against the number of links, one line per planner (like the paper's Figure 5)."""
    data = par10_by_size(records)
    if not data:
        return None
    try:
        import matplotlib
    except ImportError:
        raise UnsupportedFeature(
            "the PAR10 plot needs matplotlib", hint="pip install 'smtplan-amao[bench]'"
        ) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for name, points in data.items():
        ax.plot(list(points), list(points.values()), marker="o", label=name)
    ax.set_xticks(sorted({k for points in data.values() for k in points}))
    ax.set_xlabel("number of links")
    ax.set_ylabel("PAR10 (CPU s)")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def formulation_pairs(runs: list[Record]) -> list[tuple[float, float]]:
    """(Original, Modified) PAR10 for every base problem run in both formulations."""
    pairs: dict[tuple, dict[str, float]] = defaultdict(dict)
    for r in runs:
        p = r.get("params") or {}
        key = (p.get("gravity"), p.get("speed_g"), p.get("accel_g"), p.get("links"), p.get("task"))
        pairs[key][str(p.get("formulation"))] = par10(r)
    return [
        (v["original"], v["modified"])
        for v in pairs.values()
        if len(v.keys() & {"original", "modified"}) == 2
    ]


def wilcoxon_section(records: list[Record]) -> str:
    rows = []
    for name, runs in by_planner(records).items():
        pairs = formulation_pairs(runs)
        if not pairs:
            continue
        rows.append([f"`{name}`", len(pairs), *wilcoxon_cells(pairs)])
    if not rows:
        return "No problem was run in both formulations."
    header = ["planner", "pairs", "median Original", "median Modified", "W", "p", "verdict"]
    return markdown_table(header, rows)


def wilcoxon_cells(pairs: list[tuple[float, float]], alpha: float = 0.05) -> list[str]:
    original, modified = [a for a, _ in pairs], [b for _, b in pairs]
    medians = [_fmt(statistics.median(original)), _fmt(statistics.median(modified))]
    if all(a == b for a, b in pairs):
        return [*medians, "–", "–", "no difference"]
    from scipy.stats import wilcoxon

    test = wilcoxon(original, modified)
    faster = "Modified" if sum(modified) < sum(original) else "Original"
    verdict = (
        f"{faster} faster" if test.pvalue < alpha else f"no significant difference (alpha {alpha})"
    )
    return [*medians, f"{test.statistic:.1f}", f"{test.pvalue:.3g}", verdict]
