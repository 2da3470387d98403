"""The empty plan of every problem of a manifest, simulated by our validator: where the
world left to itself first fails (livelock, chattering), if it does.

usage: python empty_runs.py FOLDER > empty-runs.tsv   (FOLDER: manifest.csv, encodings/,
problems/, as for ../make_manifest.py)"""

import csv
import sys
from pathlib import Path

from smtplan_amao.encode_wait import empty_run
from smtplan_amao.pipeline import load_task
from smtplan_amao.roots import to_float

HAPPENINGS = 300  # happenings simulated at most
BUDGET_S = 10.0  # seconds of simulation at most per problem


def main(folder: Path) -> None:
    print("problem\tformulation\tgravity\tlinks\thappenings\tfailure\tat_s\tmessage")
    with (folder / "manifest.csv").open() as handle:
        for row in csv.DictReader(handle):
            task = load_task(folder / row["domain"], folder / row["problem"], [])
            run = empty_run(task, HAPPENINGS, budget_s=BUDGET_S)
            failure = run.failure if run is not None else None
            kind = failure.kind if failure else "none"
            at = f"{to_float(failure.time):.3f}" if failure else ""
            message = failure.message if failure else ""
            count = len(run.happenings) if run is not None else 0
            cells = [row["problem"], row["formulation"], row["gravity"], row["links"]]
            print("\t".join([*cells, str(count), kind, at, message]))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
