"""Write the bench manifest of the AMAO paper's own problems.

Usage: ``python make_manifest.py FOLDER`` where FOLDER holds the paper repository's
``PDDL+/encodings`` and ``PDDL+/problems`` trees as ``encodings/`` and ``problems/``
(``problems/<formulation>/<noG|MCU|MCUA>/<noG|g01|g05|g1>/P<links>_i<instance>``, one
``baxter.pddl`` per ``encodings/<formulation>/<gravity>/``). Writes FOLDER/manifest.csv
with the columns that ``smtplan-amao bench`` and ``report`` read; ``task`` is the
instance number.
"""

from __future__ import annotations

import csv
import re
import sys
from pathlib import Path

GRAVITY = {"noG": "nog", "MCU": "mcu", "MCUA": "mcua"}
LEVEL = {"g01": "0.1", "g05": "0.5", "g1": "1"}


def rows(root: Path) -> list[dict[str, object]]:
    out = []
    for path in sorted(root.glob("problems/*/*/*/P*_i*")):
        formulation, gravity, level = path.parts[-4], path.parts[-3], path.parts[-2]
        m = re.fullmatch(r"P(\d+)_i(\d+)", path.name)
        if m is None or gravity not in GRAVITY:
            continue
        out.append(
            {
                "problem": path.relative_to(root).as_posix(),
                "domain": f"encodings/{formulation}/{gravity}/baxter.pddl",
                "formulation": formulation,
                "gravity": GRAVITY[gravity],
                "speed_g": LEVEL.get(level, "") if gravity == "MCU" else "",
                "accel_g": LEVEL.get(level, "") if gravity == "MCUA" else "",
                "links": int(m[1]),
                "task": int(m[2]),
            }
        )
    key = ("task", "links", "formulation", "gravity", "speed_g", "accel_g")
    return sorted(out, key=lambda r: tuple(str(r[k]).zfill(3) for k in key))


def main(folder: str) -> None:
    root = Path(folder)
    found = rows(root)
    with (root / "manifest.csv").open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(found[0]))
        writer.writeheader()
        writer.writerows(found)
    print(f"{len(found)} problems -> {root / 'manifest.csv'}")


if __name__ == "__main__":
    main(sys.argv[1])
