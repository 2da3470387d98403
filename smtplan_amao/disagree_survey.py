"""Both validators on many plans: the validator fixtures and a sample of the suite.

``python -m smtplan_amao.disagree_survey [--links 3,4,5] [--tasks 1,2] [--json OUT]``
prints one line per case and the disagreements with their first difference. The suite
sample is the Modified formulation (VAL cannot judge the Original MCU/MCUA domains:
see :func:`smtplan_amao.val.val_limitation`) of every gravity variant.
"""

from __future__ import annotations

import argparse
import csv
import json
from collections.abc import Iterator
from pathlib import Path

from .disagree import Comparison, compare_validators
from .plan import parse_plan

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "tests" / "fixtures" / "validator"
INSTANCES = ROOT / "instances"
Case = tuple[Path, Path, Path]  # domain, problem, plan


def fixture_cases(folder: Path = FIXTURES) -> Iterator[Case]:
    """Every plan ``NAME-*.plan`` with ``NAME-domain.pddl`` and a problem beside it."""
    for plan in sorted(folder.glob("*.plan")):
        parts = plan.stem.split("-")[:-1]
        prefixes = ["-".join(parts[:n]) for n in range(len(parts), 0, -1)]
        domain = next(
            (d for d in (folder / f"{p}-domain.pddl" for p in prefixes) if d.exists()), None
        )
        problem = next(
            (q for q in (folder / f"{p}-problem.pddl" for p in prefixes) if q.exists()), None
        )
        if domain is not None and problem is not None:
            yield domain, problem, plan


def suite_cases(
    links: set[int], tasks: set[int], formulation: str = "modified", root: Path = INSTANCES
) -> Iterator[Case]:
    """Manifest rows of the given sizes, tasks and formulation, with their witness."""
    with open(root / "manifest.csv", newline="") as handle:
        for row in csv.DictReader(handle):
            if row["formulation"] != formulation:
                continue
            if int(row["links"]) in links and int(row["task"]) in tasks:
                yield ROOT / row["domain"], root / row["problem"], root / row["witness"]


def run(cases: Iterator[Case]) -> list[Comparison]:
    results = []
    for domain, problem, plan_path in cases:
        plan = parse_plan(plan_path.read_text(), str(plan_path))
        comparison = compare_validators(domain, problem, plan, _short(plan_path))
        comparison.problem = _short(problem)
        print(comparison.describe(), flush=True)
        results.append(comparison)
    return results


def _short(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--links", default="3,4,5")
    parser.add_argument("--tasks", default="1,2")
    parser.add_argument("--instances", type=Path, default=INSTANCES)
    parser.add_argument("--no-fixtures", action="store_true")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    links = {int(x) for x in args.links.split(",")}
    tasks = {int(x) for x in args.tasks.split(",")}
    results = [] if args.no_fixtures else run(fixture_cases())
    results += run(suite_cases(links, tasks, root=args.instances))
    if args.json:
        args.json.write_text(json.dumps([c.to_json() for c in results], indent=1))
    cannot = sum(c.val == "cannot-judge" for c in results)
    disagree = sum(c.disagree for c in results)
    print(f"{len(results)} cases: {disagree} disagreements, VAL cannot judge {cannot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
