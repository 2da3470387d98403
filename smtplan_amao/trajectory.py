"""Angle trajectories of a plan: every link on both planes, from the exact simulation.

A trajectory is a list of rows, one per instant, in time order: every happening of
the validator's trace (its state after the happening) and every multiple of the
sampling step up to the end time (the exact state there, :func:`validate.state_at`).
An instant that is both a happening and a sample is one row of kind ``happening``.
Values are exact (strings such as ``"45"``, ``"1/3"``, ``"sqrt(2) + 3"``) and floats.
For a plan the validator rejects, the trajectory stops at the failure, whose row has
kind ``failure`` and holds the state in which the failing condition was checked.
"""

from __future__ import annotations

import csv
import functools
import io
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from . import ir
from .evaluate import State
from .kinematics import CONVENTION, Chain
from .plan import format_time
from .roots import Num, compare, num_str, to_float
from .validate import ValidationReport, state_at


@dataclass(frozen=True)
class Row:
    time: Num
    kind: str  # "happening", "sample" or "failure"
    state: State
    happening: int | None = None  # index in the validator's trace
    events: tuple[str, ...] = ()
    actions: tuple[str, ...] = ()


@dataclass
class Trajectory:
    chain: Chain
    rows: list[Row]
    valid: bool
    failure: str | None = None
    end_time: Num = Fraction(0)
    step: Fraction | None = None
    meta: dict[str, Any] = field(default_factory=dict)

    def angles(self, row: Row) -> list[tuple[Num, Num]]:
        return self.chain.angles(row.state.values)


def end_of(report: ValidationReport) -> Num:
    """The last instant of the trajectory: the end time, or the failure's time."""
    return report.end_time if report.failure is None else report.failure.time


MAX_SAMPLES = 100_000  # a step that asks for more is refused (rows of exact states)


def sample_count(end: Num, step: Fraction) -> int:
    """How many multiples of ``step`` lie in ``[0, end]`` (``step > 0``)."""
    return math.floor(Fraction(to_float(end)) / step) + 1


def sample_times(end: Num, step: Fraction) -> list[Fraction]:
    """``0, step, 2 step, ...`` up to ``end`` (included when it is a multiple)."""
    if step <= 0:
        raise ValueError("the sampling step must be positive")
    times, k = [], 0
    while compare(k * step, end) <= 0:
        times.append(k * step)
        k += 1
    return times


def _happening_rows(report: ValidationReport) -> list[Row]:
    rows = [
        Row(h.time, "happening", h.state, i, tuple(h.events), tuple(h.actions))
        for i, h in enumerate(report.happenings)
    ]
    failure = report.failure
    if failure is not None:
        if rows and rows[-1].happening == failure.happening:
            rows.pop()  # the failed happening's record is replaced by the failure row
        last = report.happenings[failure.happening] if report.happenings else None
        events = tuple(last.events) if last else ()
        actions = tuple(last.actions) if last else ()
        rows.append(Row(failure.time, "failure", failure.state, failure.happening, events, actions))
    return rows


def build(
    task: ir.Task, report: ValidationReport, chain: Chain, step: Fraction | None = None
) -> Trajectory:
    """The rows at every happening and, with ``step``, at every multiple of it."""
    rows = _happening_rows(report)
    end = end_of(report)
    if step is not None:
        taken = [r.time for r in rows]
        for t in sample_times(end, step):
            if any(compare(t, u) == 0 for u in taken):
                continue
            if report.failure is not None and compare(t, end) >= 0:
                continue
            rows.append(Row(t, "sample", state_at(task, report, t)))
    rows.sort(key=functools.cmp_to_key(lambda a, b: compare(a.time, b.time)))
    message = None if report.failure is None else report.failure.message
    return Trajectory(chain, rows, report.valid, message, end, step)


def _row_json(traj: Trajectory, row: Row) -> dict[str, Any]:
    links = {}
    for link, (theta, gamma) in zip(traj.chain.links, traj.angles(row), strict=True):
        links[link] = {
            traj.chain.horizontal: num_str(theta),
            traj.chain.vertical: num_str(gamma),
            f"{traj.chain.horizontal}_float": to_float(theta),
            f"{traj.chain.vertical}_float": to_float(gamma),
        }
    return {
        "time": format_time(row.time),
        "time_float": to_float(row.time),
        "kind": row.kind,
        "happening": row.happening,
        "actions": list(row.actions),
        "events": list(row.events),
        "angles": links,
    }


def to_json(traj: Trajectory) -> str:
    data = {
        "links": list(traj.chain.links),
        "base": traj.chain.links[0],
        "planes": {"horizontal": traj.chain.horizontal, "vertical": traj.chain.vertical},
        "convention": CONVENTION,
        "valid": traj.valid,
        "failure": traj.failure,
        "end_time": format_time(traj.end_time),
        "step": None if traj.step is None else format_time(traj.step),
        **traj.meta,
        "rows": [_row_json(traj, r) for r in traj.rows],
    }
    return json.dumps(data, indent=2)


def csv_header(chain: Chain) -> list[str]:
    head = ["time", "time_float", "kind", "happening", "actions", "events"]
    for link in chain.links:
        for plane in (chain.horizontal, chain.vertical):
            head += [f"{link}.{plane}", f"{link}.{plane}_float"]
    return head


def to_csv(traj: Trajectory) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(csv_header(traj.chain))
    for row in traj.rows:
        cells: list[Any] = [format_time(row.time), to_float(row.time), row.kind]
        cells += ["" if row.happening is None else row.happening]
        cells += [" ".join(row.actions), " ".join(row.events)]
        for theta, gamma in traj.angles(row):
            cells += [num_str(theta), to_float(theta), num_str(gamma), to_float(gamma)]
        writer.writerow(cells)
    return out.getvalue()


def render(traj: Trajectory, fmt: str) -> str:
    if fmt == "json":
        return to_json(traj)
    if fmt == "csv":
        return to_csv(traj)
    raise ValueError(f"unknown trajectory format {fmt!r}")


def angle_floats(traj: Trajectory, row: Row) -> Sequence[tuple[float, float]]:
    return [(to_float(t), to_float(g)) for t, g in traj.angles(row)]
