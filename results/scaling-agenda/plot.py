"""CPU time against the number of links: the goal agenda on the scaling suite, with
the 12-link problems of ../ablation-agenda/ (unsolved runs drawn at the limit)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).parent
LIMIT = 60.0


def runs(path: Path, config: str | None = None) -> list[dict]:
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    return [r for r in rows if config is None or r["config"] == config]


def main(out: Path, commit: str) -> None:
    rows = runs(HERE / f"smtplan-agenda-{commit}.jsonl")
    twelve = runs(HERE.parent / "ablation-agenda" / "ablation.jsonl", "agenda")
    rows += [r for r in twelve if r["params"]["formulation"] == "modified"]
    fig, ax = plt.subplots(figsize=(6, 4))
    for gravity, marker in (("nog", "o"), ("mcu", "s")):
        part = [r for r in rows if r["params"]["gravity"] == gravity]
        if gravity == "mcu":  # the scaling suite's MCU is 0.5; the 12-link runs too
            part = [r for r in part if r["params"]["speed_g"] == "0.5"]
        solved = [(r["params"]["links"], r["cpu_s"]) for r in part if r["reason"] == "plan"]
        failed = [r["params"]["links"] for r in part if r["reason"] != "plan"]
        label = {"nog": "NoG", "mcu": "MCU 0.5"}[gravity]
        links, seconds = [n for n, _ in solved], [s for _, s in solved]
        ax.scatter(links, seconds, marker=marker, label=f"{label} solved", alpha=0.7)
        if failed:
            ax.scatter(failed, [LIMIT] * len(failed), marker="x", label=f"{label} out of time")
    ax.set_xlabel("links")
    ax.set_ylabel("CPU s (limit 60)")
    ax.set_yscale("log")
    ax.set_title(f"smtplan-amao {commit}, preset agenda (Modified)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":  # plot.py [COMMIT [OUT]]: the runs of that commit, the latest by default
    commit = sys.argv[1] if len(sys.argv) > 1 else "1302964"
    main(Path(sys.argv[2]) if len(sys.argv) > 2 else HERE / "time-by-links.png", commit)
