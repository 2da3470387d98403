"""From a model to a validated plan with exact rational times.

Linear encodings give rational models, read exactly. A nonlinear model may put a
happening at an irrational instant; then the times of the happenings that carry
actions (and the end time) are rounded to nearby rationals and the solver is asked
again with those times fixed (as assumptions), with finer roundings until the
validator accepts the plan. Every plan is validated here; a plan the validator
rejects is an internal error and is never returned.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from . import ir
from .deepen import remaining
from .encode_happening import HappeningEncoder
from .encode_terms import smt_name
from .errors import InternalError, UnsupportedFeature
from .plan import Plan, PlanStep
from .timebox import Expired, timebox
from .trace import Checkpoint
from .validate import ValidationReport, validate
from .validate_prefix import checkpoint_before, prefix_checkpoint

DENOMINATORS = (1000, 10**6, 10**9, 10**12)
GRID_TIMEOUT = 60.0
ROUNDING_S = 2.0  # the validator's tries of an irrational model's times rounded


class NoRationalSchedule(InternalError):
    """The model's actions work only at irrational instants (e.g. exactly when a link
    reaches an equality threshold): another model is needed."""


class RejectedModel(InternalError):
    """The validator rejects the plan of a model: one of the encoding's documented
    approximations (``encodings/README.md``) met a case where it differs. The planner
    fills in the models rejected so far and whether the cone of influence dropped part
    of the task (then a search with the whole task may still succeed)."""

    rejected: Sequence[str] = ()
    cone_dropped: bool = False


def block_pattern(enc: HappeningEncoder, n: int) -> None:
    """Exclude the current model's choice of actions at bound ``n`` (for that bound only)."""
    b = enc.b
    chosen = [
        var if b.value(var) is True else b.not_(var)
        for hv in enc.happenings[: n + 1]
        for slot in hv.slots
        for _, var in slot
    ]
    enc.require(b.implies(enc.end_literal(n), b.not_(b.and_(chosen))))


def read_plan(enc: HappeningEncoder, n: int) -> tuple[Plan, bool]:
    """The plan of the current model at bound ``n``.

    ``exact`` is False when an acting time or the end time is irrational (happenings
    without actions, e.g. at an event, are not printed and may be irrational).
    """
    b = enc.b
    steps: list[PlanStep] = []
    exact = True
    for hv in enc.happenings[: n + 1]:
        names = [name for slot in hv.slots for name, var in slot if b.value(var) is True]
        value = b.value(hv.time)
        if names or hv is enc.happenings[n]:
            if not isinstance(value, Fraction):
                exact = False
                value = Fraction(value).limit_denominator(10**12)
            steps.extend(PlanStep(value, name) for name in names)
    end = b.value(enc.happenings[n].time)
    end = end if isinstance(end, Fraction) else Fraction(end).limit_denominator(10**12)
    return Plan(steps=steps, end_time=end), exact


Pattern = list[list[bool]]  # per slot, per action: chosen?
Entry = tuple[Pattern, Any, str]  # actions, time value (None: free), rounding mode


def _snapshot(enc: HappeningEncoder, n: int) -> list[tuple[Pattern, Any]]:
    b = enc.b
    return [
        ([[b.value(v) is True for _, v in slot] for slot in hv.slots], b.value(hv.time))
        for hv in enc.happenings[: n + 1]
    ]


def _layouts(snap: list[tuple[Pattern, Any]]) -> list[list[Entry]]:
    """The model's schedule with rational times; then, around the first irrational acting
    (or end) happening, and then around every one, a free happening (the event at the
    irrational instant) inserted before it (its actions rounded up) or after it (rounded
    down)."""
    last = len(snap) - 1
    empty = [[False] * len(slot) for slot in snap[0][0]]
    base: list[Entry] = []
    for i, (pattern, value) in enumerate(snap):
        acting = i > 0 and any(any(slot) for slot in pattern)
        mode = "up" if i == last else "near"
        base.append((pattern, value if acting or i == last else None, mode))
    layouts = [base]
    irrational = [i for i, e in enumerate(base) if e[1] is not None and not _rational(e[1])]
    free: Entry = (empty, None, "near")
    for chosen in ([irrational[0]], irrational) if irrational else ():
        # the event at each chosen instant keeps a happening of its own, the actions move
        # just after it (rounded up) or just before it (rounded down)
        for mode, before in (("up", True), ("down", False)):
            layout: list[Entry] = []
            for i, (pattern, value, m) in enumerate(base):
                if i not in chosen:
                    layout.append((pattern, value, m))
                    continue
                moved: Entry = (pattern, value, mode)
                layout.extend([free, moved] if before else [moved, free])
            if layout not in layouts:
                layouts.append(layout)
    return layouts


def _rational(value: Any) -> bool:
    return isinstance(value, Fraction)


def _round(value: Any, den: int, mode: str) -> Fraction:
    if _rational(value):
        return value
    if mode == "up":
        return Fraction(math.ceil(Fraction(value) * den), den)
    if mode == "down":
        return Fraction(math.floor(Fraction(value) * den), den)
    return Fraction(value).limit_denominator(den)


def _assumptions(enc: HappeningEncoder, layout: list[Entry], den: int) -> list[Any]:
    b = enc.b
    while len(enc.happenings) < len(layout):
        enc.extend()
    out = [enc.end_literal(len(layout) - 1)]
    for hv, (pattern, value, mode) in zip(enc.happenings, layout, strict=False):
        for slot, chosen in zip(hv.slots, pattern, strict=True):
            out.extend(v if c else b.not_(v) for (_, v), c in zip(slot, chosen, strict=True))
        if value is not None:
            out.append(b.cmp("=", hv.time, b.num(_round(value, den, mode))))
    return out


def rationalise(
    enc: HappeningEncoder, n: int, rounds: int = 3, deadline: float | None = None
) -> tuple[Plan, int] | None:
    """Re-solve with the model's actions kept and their times fixed to nearby rationals.

    Tries the layouts of :func:`_layouts` at finer and finer roundings; a new model
    that is still irrational elsewhere is rationalised again (a few rounds at most).
    Returns the plan and the bound it was found at, or None.
    """
    for layout in _layouts(_snapshot(enc, n)):
        m = len(layout) - 1
        for den in DENOMINATORS:
            if enc.b.check(_assumptions(enc, layout, den), remaining(deadline)) != "sat":
                continue
            plan, exact = read_plan(enc, m)
            if exact:
                return plan, m
            deeper = rationalise(enc, m, rounds - 1, deadline) if rounds > 1 else None
            if deeper is not None:
                return deeper
    return None


def on_grid(
    enc: HappeningEncoder, n: int, den: int = 1000, deadline: float | None = None
) -> Plan | None:
    """Last resort: ask for a plan at bound ``n`` whose acting and end times are multiples
    of ``1/den`` (integers appear only in this check, under its own assumption)."""
    b = enc.b
    lit = b.boolean(smt_name("grid", n, den))
    for i, hv in enumerate(enc.happenings[: n + 1]):
        if i == 0:
            continue
        tick = b.mul([b.num(Fraction(1, den)), b.integer_as_real(smt_name("k", n, den, i))])
        acting = b.or_([v for slot in hv.slots for _, v in slot] + ([b.true] if i == n else []))
        enc.require(b.implies(b.and_([lit, acting]), b.cmp("=", hv.time, tick)))
    left = remaining(deadline)
    if (
        b.check(
            [enc.end_literal(n), lit], GRID_TIMEOUT if left is None else min(GRID_TIMEOUT, left)
        )
        != "sat"
    ):
        return None
    plan, exact = read_plan(enc, n)
    return plan if exact else None


def decode(
    task: ir.Task,
    enc: HappeningEncoder,
    n: int,
    tidy: bool = True,
    deadline: float | None = None,
    tidy_s: float | None = None,
) -> tuple[Plan, ValidationReport]:
    """The validated plan of the current model (raises InternalError if invalid); with
    ``tidy``, long times are shortened where the validator still accepts the plan (for
    at most ``tidy_s`` seconds if given, boxed: else until ``deadline``)."""
    plan, exact = read_plan(enc, n)
    if not exact:
        # first the validator on nearby rational times (cheap, mostly: a rounding can
        # put a plan's events at irrational instants, whose simulation in sympy may take
        # minutes; boxed), then the solver again
        rounded = None
        with contextlib.suppress(Expired), timebox(_box(ROUNDING_S, deadline)):
            rounded = _rounded(task, plan, enc.config.separation, enc.empty)
        if rounded is not None:
            return rounded
        rational = rationalise(enc, n, deadline=deadline)
        if rational is None:
            grid = on_grid(enc, n, deadline=deadline)
            rational = None if grid is None else (grid, n)
        if rational is None:
            raise NoRationalSchedule("no rational schedule near the solver's irrational model")
        plan, _ = rational
    report = _validate(task, plan, enc.empty)
    if report.failure is not None and report.failure.kind == "undefined":
        # the encoding gives a fluent without an initial value an arbitrary one; a model
        # that reads it before an effect assigns it is no plan (strict PDDL semantics)
        raise UnsupportedFeature(
            "planning with a numeric fluent that is read before it has a value",
            found=report.failure.message,
            hint="give it a value in :init",
        )
    if not report.valid:
        raise RejectedModel(
            "the planner produced a plan the validator rejects:\n" + report.describe()
        )
    if not tidy:
        return plan, report
    gap, empty = enc.config.separation, enc.empty
    if tidy_s is None:
        return tidy_times(task, plan, report, gap, empty, deadline=deadline)
    with contextlib.suppress(Expired), timebox(_box(tidy_s, deadline)):
        return tidy_times(task, plan, report, gap, empty)
    return plan, report  # (a validation of a rounding may take long: MCUA, in sympy)


def _box(seconds: float, deadline: float | None) -> float:
    """A time box of ``seconds`` within the search's ``deadline``."""
    left = remaining(deadline)
    return seconds if left is None else min(seconds, left)


def _validate(task: ir.Task, plan: Plan, empty: ValidationReport | None) -> ValidationReport:
    """``validate``, starting at the plan's first steps on the empty plan's run."""
    return validate(task, plan, resume=prefix_checkpoint(task, empty, plan))


def _decimal(t: Fraction, places: int = 12) -> bool:
    return (t * 10**places).denominator == 1


def tidy_times(
    task: ir.Task,
    plan: Plan,
    report: ValidationReport,
    gap: Fraction = Fraction(0),
    empty: ValidationReport | None = None,
    deadline: float | None = None,
) -> tuple[Plan, ValidationReport]:
    """Short decimal times in place of a model's long ones (nonlinear solving picks
    dyadic sample points such as 10.900000000000002131628...), when the validator
    accepts the rounded plan and its steps stay ``gap`` apart; otherwise (or past
    ``deadline``, ``time.time()``) the plan as it is."""
    times = [s.time for s in plan.steps] + [plan.end()]
    if all(_decimal(t) for t in times):
        return plan, report
    return _rounded(task, plan, gap, empty, deadline, report) or (plan, report)


def _rounded(
    task: ir.Task,
    plan: Plan,
    gap: Fraction,
    empty: ValidationReport | None = None,
    deadline: float | None = None,
    report: ValidationReport | None = None,
) -> tuple[Plan, ValidationReport] | None:
    """The first rounding of the plan's times (1/1000, 1/10^6, 1/10^9; nearest, up, down)
    that the validator accepts, its steps ``gap`` apart; None if none does (or none
    before ``deadline``). With the plan's ``report``, each rounding is simulated from
    the plan's last checkpoint before its first changed time."""
    for den in DENOMINATORS[:3]:
        for mode in ("near", "up", "down"):
            if deadline is not None and time.time() > deadline:
                return None
            steps = [
                PlanStep(_round_time(s.time, den, mode), s.action, s.duration) for s in plan.steps
            ]
            end = _round_time(plan.end(), den, mode)
            candidate = Plan(steps=steps, end_time=max([end, *(s.time for s in steps)]))
            if not candidate.separated(gap):
                continue
            later = None if report is None else _unchanged_until(report, plan, candidate)
            resume = later or prefix_checkpoint(task, empty, candidate)
            verdict = validate(task, candidate, resume=resume)
            if verdict.valid:
                return candidate, verdict
    return None


def _unchanged_until(report: ValidationReport, plan: Plan, rounded: Plan) -> Checkpoint | None:
    """The checkpoint of ``plan``'s run from which ``rounded`` (the same steps, some
    times changed) can be simulated: the last before its first changed time."""
    moved = [
        min(a.time, b.time)
        for a, b in zip(plan.steps, rounded.steps, strict=True)
        if a.time != b.time
    ]
    if not moved:
        return None  # only the end time changed: cheap from the start's checkpoint too
    return checkpoint_before(report, rounded, min(moved))


def _round_time(t: Fraction, den: int, mode: str) -> Fraction:
    if _decimal(t):
        return t
    scaled = t * den
    k = {"near": round(scaled), "up": math.ceil(scaled), "down": math.floor(scaled)}[mode]
    return Fraction(k, den)
