"""Timed plans: dataclasses, readers (our VAL style, ENHSP's, our JSON) and writers.

Our VAL-style format, one step a line, times exact::

    0.000: (start-increase l1 l2 v) [0.000]
    3/2: (stop-increase l1 l2 v) [0.000]
    ; end 12.5

Times are decimals (read exactly: ``1.25`` is 5/4) or fractions ``p/q``. The end
time is given by ``; end T`` or ``T: @PlanEND``; without one it is the time of the
last step. ENHSP's output is read too: ``t: (a args)``, ``t: -----waiting---- [t_end]``
(the end is at least ``t + d``) and ``t: @PlanEND``; when the file holds ENHSP's
whole log, only the lines after ``Found Plan:`` are read. Steps at one time keep
their file order. The writers print times exactly (a finite decimal when the time
has one, else ``p/q``), so a printed plan reads back to the same plan.
"""

from __future__ import annotations

import itertools
import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from .errors import InputError, Position
from .exact_number import NumberOutOfRange, exact_number

_TIME = re.compile(r"^(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$|^\d+/\d+$")
_LINE = re.compile(r"^(?P<time>[^:\s]*)\s*:\s*(?P<body>.*)$")
_DURATION = re.compile(r"^\[\s*(?P<d>[^\]\s]*)\s*\]$")
_WAITING = re.compile(r"^-+\s*waiting\s*-+\s*(?P<rest>.*)$", re.IGNORECASE)
_END_COMMENT = re.compile(r"^;\s*end\s+(?P<t>\S+)\s*$", re.IGNORECASE)


@dataclass(frozen=True)
class PlanStep:
    time: Fraction
    action: str  # canonical: lower case, single spaces, e.g. "(stop l1 l2 v)"
    duration: Fraction | None = None
    line: int = 0  # 1-based source line, 0 when built in code


@dataclass
class Plan:
    steps: list[PlanStep] = field(default_factory=list)
    end_time: Fraction | None = None  # explicit end, None: the last step's time
    source: str = "<plan>"

    def end(self) -> Fraction:
        if self.end_time is not None:
            return self.end_time
        return max((s.time for s in self.steps), default=Fraction(0))

    def happenings(self) -> list[tuple[Fraction, list[PlanStep]]]:
        """Steps grouped by time, in time order, file order within a time."""
        groups: dict[Fraction, list[PlanStep]] = {}
        for step in sorted(self.steps, key=lambda s: s.time):
            groups.setdefault(step.time, []).append(step)
        return list(groups.items())

    def separated(self, gap: Fraction) -> bool:
        """Every two steps at least ``gap`` apart (trivially true for ``gap`` 0)."""
        times = sorted(s.time for s in self.steps)
        return gap == 0 or all(b - a >= gap for a, b in itertools.pairwise(times))


def canonical_action(text: str) -> str:
    """``( name  a b )`` as ``(name a b)``; the case is kept (the task's lookup folds it
    when the domain's names are case-insensitive)."""
    inner = text.strip()[1:-1].split()
    return "(" + " ".join(inner) + ")"


# -- reading ------------------------------------------------------------------
def read_plan(path: str | Path) -> Plan:
    """Read a plan file in any supported format (InputError on bad input)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read plan file: {exc}", Position(str(path), 1, 1)) from exc
    return parse_plan(text, str(path))


def parse_plan(text: str, source: str = "<plan>") -> Plan:
    if text.lstrip().startswith("{"):
        return _parse_json(text, source)
    lines = text.splitlines()
    first, stop_at_junk = _enhsp_start(lines)
    plan = Plan(source=source)
    waits: list[Fraction] = []
    for number in range(first, len(lines)):
        if not _read_line(lines[number], number + 1, plan, waits, stop_at_junk):
            break
    if waits:
        # a wait's end bounds the plan's end from below; steps may follow the last wait
        explicit = [] if plan.end_time is None else [plan.end_time]
        plan.end_time = max([*waits, *explicit, *(s.time for s in plan.steps)])
    _check_end(plan)
    plan.steps.sort(key=lambda s: s.time)
    return plan


def _enhsp_start(lines: Sequence[str]) -> tuple[int, bool]:
    for i, line in enumerate(lines):
        if line.strip().lower() == "found plan:":
            return i + 1, True
    return 0, False


def _read_line(raw: str, number: int, plan: Plan, waits: list[Fraction], lenient: bool) -> bool:
    """Read one line into ``plan``; False when an ENHSP log's plan part has ended."""
    stripped = raw.strip()
    col = len(raw) - len(raw.lstrip()) + 1
    if not stripped:
        return True
    if stripped.startswith(";"):
        end = _END_COMMENT.match(stripped)
        if end:
            plan.end_time = _time(
                end.group("t"), plan.source, number, raw.index(end.group("t")) + 1
            )
        return True
    match = _LINE.match(stripped)
    if match is None or not _TIME.match(match.group("time")):
        if lenient:
            return False
    if match is None or not match.group("time"):
        raise _error(
            "expected a plan step", plan.source, number, col, "'TIME: (action args)'", stripped
        )
    time = _time(match.group("time"), plan.source, number, col)
    body = match.group("body").split(";", 1)[0].strip()
    body_col = raw.index(match.group("body"), col - 1) + 1 if match.group("body") else len(raw) + 1
    _read_body(body, time, plan, waits, (number, body_col))
    return True


def _read_body(
    body: str, time: Fraction, plan: Plan, waits: list[Fraction], at: tuple[int, int]
) -> None:
    number, col = at
    if body.lower() == "@planend":
        plan.end_time = time
        return
    waiting = _WAITING.match(body)
    if waiting:
        # ENHSP writes the instant the wait ends in brackets, not its length
        until = _duration(waiting.group("rest"), plan.source, number, col, required=True)
        waits.append(until if until is not None else time)
        return
    if not body.startswith("(") or ")" not in body:
        raise _error(
            "expected an action", plan.source, number, col, "'(name args)'", body or "end of line"
        )
    close = body.index(")")
    action, rest = body[: close + 1], body[close + 1 :].strip()
    if "(" in action[1:] or len(action) <= 2:
        raise _error("malformed action", plan.source, number, col, "'(name args)'", action)
    duration = _duration(rest, plan.source, number, col + close + 1, required=False)
    plan.steps.append(PlanStep(time, canonical_action(action), duration, number))


def _duration(text: str, source: str, number: int, col: int, required: bool) -> Fraction | None:
    if not text and not required:
        return None
    match = _DURATION.match(text)
    if match is None:
        raise _error(
            "expected a duration", source, number, col, "'[NUMBER]'", text or "end of line"
        )
    return _time(match.group("d"), source, number, col)


def _time(text: str, source: str, number: int, col: int) -> Fraction:
    try:
        value = exact_number(text) if _TIME.match(text) else None
    except NumberOutOfRange as exc:
        raise _error(f"time out of range: {exc}", source, number, col, "a number", text) from exc
    if value is None:
        raise _error(
            "bad time", source, number, col, "a non-negative number such as 1.5 or 3/2", text
        )
    return value


def _check_end(plan: Plan) -> None:
    if plan.end_time is None or not plan.steps:
        return
    last = max(plan.steps, key=lambda s: s.time)
    if plan.end_time < last.time:
        raise _error(
            "plan end time is before the last step",
            plan.source,
            last.line or 1,  # a JSON plan has no lines: its first
            1,
            f"an end time >= {format_time(last.time)}",
            format_time(plan.end_time),
        )


def _error(message: str, source: str, line: int, col: int, expected: str, found: str) -> InputError:
    return InputError(message, Position(source, line, col), ("plan",), expected, repr(found))


def _parse_json(text: str, source: str) -> Plan:
    try:
        data = json.loads(text)
        plan = Plan(source=source)
        for happening in data["happenings"]:
            time = _json_time(happening["time"])
            for action in happening.get("actions", []):
                if not isinstance(action, str):
                    raise TypeError(f'an action must be a string such as "(a x)", not {action!r}')
                plan.steps.append(PlanStep(time, canonical_action(action)))
        if data.get("end_time") is not None:
            plan.end_time = _json_time(data["end_time"])
    except (ValueError, KeyError, TypeError, ZeroDivisionError, OverflowError) as exc:
        raise InputError(f"bad JSON plan: {exc}", Position(source, 1, 1), ("plan",)) from exc
    _check_end(plan)
    return plan


def _json_time(value: object) -> Fraction:
    """A time of a JSON plan: a non-negative number, or its text (``"3/2"``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise TypeError(f"a time must be a number or its text, not {value!r}")
    exact = exact_number(value) if isinstance(value, str) else Fraction(value)
    if exact is None or exact < 0:
        raise ValueError(f"a time must be a non-negative number, not {value!r}")
    return exact


# -- writing ------------------------------------------------------------------
def format_time(t: Any) -> str:
    """Exact text of a time: a decimal with at least 3 places when finite, else p/q."""
    if not isinstance(t, (Fraction, int)):
        return str(t)
    t = Fraction(t)
    den, places = t.denominator, 0
    for p in (2, 5):
        while den % p == 0:
            den //= p
    if den != 1:
        return f"{t.numerator}/{t.denominator}"
    while (t * 10**places).denominator != 1:
        places += 1
    places = max(places, 3)
    scaled = t.numerator * 10**places // t.denominator
    sign = "-" if scaled < 0 else ""
    digits = str(abs(scaled)).rjust(places + 1, "0")
    return f"{sign}{digits[:-places]}.{digits[-places:]}"


def write_val(plan: Plan) -> str:
    """Our VAL-style text, ending with an explicit ``; end T`` line."""
    lines = [
        f"{format_time(s.time)}: {s.action} [{format_time(s.duration or 0)}]" for s in plan.steps
    ]
    lines.append(f"; end {format_time(plan.end())}")
    return "\n".join(lines) + "\n"


def plan_to_json(
    plan: Plan,
    status: str = "plan",
    events: Iterable[tuple[Any, Sequence[str]]] = (),
) -> dict[str, Any]:
    """JSON-ready dict; ``events`` adds (time, names) of events from a simulation."""
    table: dict[str, dict[str, Any]] = {}
    for time, steps in plan.happenings():
        table[format_time(time)] = _happening(time, [s.action for s in steps], [])
    for time, names in events:
        entry = table.setdefault(format_time(time), _happening(time, [], []))
        entry["events"].extend(names)
    ordered = sorted(table.values(), key=lambda h: h["time_float"])
    end = plan.end()
    return {
        "status": status,
        "happenings": ordered,
        "end_time": format_time(end),
        "end_time_float": float(end),
    }


def _happening(time: Any, actions: list[str], events: list[str]) -> dict[str, Any]:
    from .roots import to_float

    return {
        "time": format_time(time),
        "time_float": to_float(time),
        "actions": actions,
        "events": events,
    }
