"""VAL's verbose (``-v``) output read back as a trace of happenings.

VAL prints, after "Plan Validation details", one block per happening::

    Checking next happening (time 8.465)          <- a plan step, or the flow up to it
    Updating (angle l1 v) (134.4) by 303.7 assignment
    EVENT triggered at (time 8.465)               <- one cascade level
    Triggered event (back-to-zero l2 v)
    Deleting (wrap-ready l2 v)
    Adding (wrap-ready l2 v)
    Activated process (move-increase l2 v)

and, where it stops, a line saying why ("Attempt to trigger event (e) twice",
"Plan failed because of unsatisfied precondition in:" and the action). ``Updating``
gives the old value and either the new value (``assignment``) or the change
(``increase`` ...). Times and values are printed with about 10 significant digits.
The initial state is not printed: the trace is replayed from ours.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_BLOCK = re.compile(r"^(Checking next happening|EVENT triggered at) \(time ([-+0-9.eE]+)\)")
_UPDATE = re.compile(r"^Updating (\(.*?\)) \(([^()]*)\) by (\S+) (\S+)$")
_ATOM = re.compile(r"^(Adding|Deleting) (\(.*\))$")
_EVENT = re.compile(r"^Triggered event (\(.*\))$")
_STOPS = (
    "Attempt to trigger event",
    "Plan failed because of",
    "Event cascades of",
    "Mutex violation",
)


@dataclass
class ValBlock:
    """One happening (a step or the flow up to it) or one cascade level, as VAL printed it."""

    time: float
    is_event_level: bool
    events: list[str] = field(default_factory=list)
    adds: list[str] = field(default_factory=list)
    deletes: list[str] = field(default_factory=list)
    updates: dict[str, float] = field(default_factory=dict)  # fluent -> value after
    stop: str = ""  # why VAL stopped here, if it did


def parse_verbose(output: str) -> list[ValBlock]:
    """VAL's happenings in order; the last has ``stop`` set if VAL gave up there."""
    start = output.find("Plan Validation details")
    lines = [line.strip() for line in output[max(start, 0) :].splitlines()]
    blocks: list[ValBlock] = []
    for index, line in enumerate(lines):
        head = _BLOCK.match(line)
        if head:
            blocks.append(ValBlock(float(head.group(2)), head.group(1).startswith("EVENT")))
        elif blocks:
            _read_line(blocks[-1], line, lines[index + 1 : index + 2])
    return blocks


def _read_line(block: ValBlock, line: str, following: list[str]) -> None:
    if match := _UPDATE.match(line):
        fluent, old, by, op = match.groups()
        block.updates[_canon(fluent)] = _updated(float(old), float(by), op)
    elif match := _ATOM.match(line):
        (block.adds if match.group(1) == "Adding" else block.deletes).append(_canon(match.group(2)))
    elif match := _EVENT.match(line):
        block.events.append(_canon(match.group(1)))
    elif not block.stop and line.startswith(_STOPS):
        block.stop = " ".join([line] + [f for f in following if f.startswith("(")])


def _updated(old: float, by: float, op: str) -> float:
    if op == "increase":
        return old + by
    if op == "decrease":
        return old - by
    if op == "scale-up":
        return old * by
    if op == "scale-down":
        return old / by
    return by  # assignment


def _canon(text: str) -> str:
    return "(" + " ".join(text.strip("() ").lower().split()) + ")"


@dataclass
class ValState:
    """VAL's state replayed: true atoms and numeric values."""

    true: set[str]
    values: dict[str, float]

    def apply(self, block: ValBlock) -> None:
        self.true -= set(block.deletes)
        self.true |= set(block.adds)
        self.values.update(block.updates)


def clusters(blocks: list[ValBlock], gap: float) -> list[list[ValBlock]]:
    """Blocks grouped into instants: consecutive blocks less than ``gap`` apart."""
    groups: list[list[ValBlock]] = []
    for block in blocks:
        if groups and block.time - groups[-1][-1].time < gap:
            groups[-1].append(block)
        else:
            groups.append([block])
    return groups
