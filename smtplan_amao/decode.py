"""From a model to a validated plan with exact rational times.

Linear encodings give rational models, read exactly. A nonlinear model may put a
happening at an irrational instant; then the times of the happenings that carry
actions (and the end time) are rounded to nearby rationals and the solver is asked
again with those times fixed (as assumptions), with finer roundings until the
validator accepts the plan. Every plan is validated here; a plan the validator
rejects is an internal error and is never returned.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from . import ir
from .encode_happening import HappeningEncoder
from .errors import InternalError
from .plan import Plan, PlanStep
from .validate import ValidationReport, validate

DENOMINATORS = (1000, 10**6, 10**9, 10**12)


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


def _acting(enc: HappeningEncoder, n: int) -> list[int]:
    return [
        i
        for i, hv in enumerate(enc.happenings[: n + 1])
        if i > 0 and any(enc.b.value(var) is True for slot in hv.slots for _, var in slot)
    ]


def _fixings(enc: HappeningEncoder, n: int, m: int, den: int) -> list[Any]:
    """The model's actions kept; acting times rounded to ``1/den``; the end (at ``m``) up."""
    b = enc.b
    out = []
    for hv in enc.happenings[: n + 1]:
        for slot in hv.slots:
            out.extend(var if b.value(var) is True else b.not_(var) for _, var in slot)
    for i in _acting(enc, n):
        approx = Fraction(b.value(enc.happenings[i].time)).limit_denominator(den)
        out.append(b.cmp("=", enc.happenings[i].time, b.num(approx)))
    end = Fraction(b.value(enc.happenings[n].time))
    up = Fraction(math.ceil(end * den), den)
    out.append(b.cmp("=", enc.happenings[m].time, b.num(up)))
    return out


def rationalise(enc: HappeningEncoder, n: int) -> tuple[Plan, int] | None:
    """Re-solve with the model's actions kept and their times and the end fixed to rationals.

    First at bound ``n``; then at ``n + 1``, where an irrational last happening (an
    event) can stay and the end comes a little later. Returns the plan and its bound.
    """
    snapshot = {den: _fixings(enc, n, n, den) for den in DENOMINATORS}
    if len(enc.happenings) <= n + 1:
        enc.extend()
    b = enc.b
    quiet = [b.not_(var) for slot in enc.happenings[n + 1].slots for _, var in slot]
    later = {den: _fixings(enc, n, n + 1, den) + quiet for den in DENOMINATORS}
    for m, table in ((n, snapshot), (n + 1, later)):
        for den in DENOMINATORS:
            if b.check([enc.end_literal(m), *table[den]], None) == "sat":
                plan, exact = read_plan(enc, m)
                if exact:
                    return plan, m
    return None


def decode(task: ir.Task, enc: HappeningEncoder, n: int) -> tuple[Plan, ValidationReport]:
    """The validated plan of the current model (raises InternalError if invalid)."""
    plan, exact = read_plan(enc, n)
    if not exact:
        rational = rationalise(enc, n)
        if rational is None:
            raise InternalError("no rational schedule near the solver's irrational model")
        plan, _ = rational
    report = validate(task, plan)
    if not report.valid:
        raise InternalError(
            "the planner produced a plan the validator rejects:\n" + report.describe()
        )
    return plan, report
