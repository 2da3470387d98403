"""Two planners of one bench JSONL file, by formulation and gravity: solved, median wall
time of the solved, and the geometric mean of the second's wall time over the first's on
the problems both solved.  usage: python compare.py RUNS.jsonl"""

import json
import math
import statistics
import sys
from collections import defaultdict


def group(problem: str) -> str:
    """``problems/modified/mcu-0.5/n12-t1.pddl`` -> ``modified/mcu``."""
    parts = problem.split("/")
    return parts[1] + "/" + parts[2].split("-")[0]


def main(path: str) -> None:
    with open(path) as f:
        rows = [json.loads(line) for line in f]
    by: dict[str, dict] = defaultdict(dict)
    for r in rows:
        by[r["problem"]][r["planner"]] = r
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    for g in [*sorted({group(k) for k in by}), "all"]:
        keys = [k for k in by if g in ("all", group(k))]
        line = f"{g:14s}"
        for p in planners:
            wall = [by[k][p]["wall_s"] for k in keys if by[k].get(p, {}).get("status") == "solved"]
            median = statistics.median(wall) if wall else float("nan")
            name = p.removeprefix("smtplan:")[:24]
            line += f" | {name}: {len(wall)}/{len(keys)} median {median:.2f} s"
        both = [
            k for k in keys if all(by[k].get(p, {}).get("status") == "solved" for p in planners)
        ]
        if len(planners) == 2 and both:
            logs = [
                math.log(by[k][planners[1]]["wall_s"] / by[k][planners[0]]["wall_s"]) for k in both
            ]
            line += f" | x{math.exp(sum(logs) / len(logs)):.3f} on {len(both)}"
        print(line)


if __name__ == "__main__":
    main(sys.argv[1])
