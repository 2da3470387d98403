"""Better plans at the bound found: the earliest end (makespan) or the problem's metric.

A loop of solver calls at the same bound, each asking for a strictly better objective
than the last validated plan's, until the solver says unsat (optimal at this bound), the
rounds or the time run out. The objective is read on the last state of happening ``n``
(the metric) or is its time (makespan); the value to beat is taken from the validator's
final state of the plan, not from the model, so that every step compares validated plans.
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Any

from . import ir
from .decode import decode, tidy_times
from .deepen import remaining
from .encode_happening import HappeningEncoder
from .errors import SmtplanError
from .evaluate import value
from .plan import Plan, format_time
from .validate import ValidationReport

TARGETS = ("none", "makespan", "metric", "auto")
AUTO_BUDGET_S = 10.0  # ``auto`` optimises the problem's metric for at most this long,
AUTO_SHARE = 0.5  # and for at most this share of the time the search took (at least 1 s)


def target_of(choice: str | bool, task: ir.Task) -> ir.Metric | None:
    """The objective to optimise, or None. ``auto``: the problem's metric, if it has one."""
    if choice in (True, "makespan"):
        return ir.Metric("minimize", None, "total-time")
    if choice in ("metric", "auto"):
        return task.metric
    return None


def metric_fluents(metric: ir.Metric | None) -> frozenset[str]:
    return frozenset() if metric is None or metric.expr is None else metric.expr.variables()


def improve(
    task: ir.Task,
    enc: HappeningEncoder,
    n: int,
    found: tuple[Plan, ValidationReport],
    metric: ir.Metric,
    deadline: float | None,
    rounds: int = 25,
) -> tuple[Plan, ValidationReport, bool]:
    """The best plan found and whether it is proven optimal at bound ``n``."""
    b = enc.b
    plan, report = found
    objective = _objective(enc, n, metric)
    op = "<" if metric.direction == "minimize" else ">"
    optimal = False
    for _ in range(rounds):
        better = b.cmp(op, objective, b.num(_as_fraction(_current(report, metric))))
        answer = b.check([enc.end_literal(n), better], remaining(deadline))
        if answer != "sat":
            optimal = answer == "unsat"
            break
        try:  # untidied: a short decimal time may be a little worse than the model's own
            plan, report = decode(task, enc, n, tidy=False)
        except SmtplanError:  # a better model without a validated plan: keep the best one
            break
    return (*_tidy_if_long(task, plan, report, enc), optimal)


def _tidy_if_long(
    task: ir.Task, plan: Plan, report: ValidationReport, enc: HappeningEncoder
) -> tuple[Plan, ValidationReport]:
    """Short decimals in place of the long dyadic times of a nonlinear model (already an
    approximation of an irrational optimum); an exact rational optimum such as 10/3 stays."""
    times = [s.time for s in plan.steps] + [plan.end()]
    if all(_short(t) for t in times):
        return plan, report
    return tidy_times(task, plan, report, enc.config.separation, enc.empty)


def _short(time: Fraction) -> bool:
    """A time worth keeping as it is: a decimal of at most 9 places, or a fraction with a
    small denominator (10/3); nonlinear models give dyadic ones such as ``k / 2^38`` (or
    ``k / 8192``: a power of two that is not a decimal's is never kept)."""
    den = time.denominator
    return 10**9 % den == 0 or (den <= 10**4 and den & (den - 1) != 0)


def describe(metric: ir.Metric, report: ValidationReport) -> str:
    """``makespan 10/3`` or ``minimize (cost) = 5``: the objective of a validated plan."""
    number = format_time(_current(report, metric))
    return (
        f"makespan {number}"
        if metric.expr is None
        else f"{metric.direction} {metric.text} = {number}"
    )


def deadline_for(choice: str | bool, deadline: float | None, spent: float) -> float | None:
    """``auto`` gets a short budget (a share of the ``spent`` search time, at least 1 s, at
    most ``AUTO_BUDGET_S``): a plan found in a second is not held up for ten; an explicit
    choice runs until the time limit."""
    return deadline if choice != "auto" else short_deadline(deadline, spent)


def short_deadline(deadline: float | None, spent: float) -> float:
    """The end of a short budget for an optional pass: half the ``spent`` search time,
    at least 1 s, at most ``AUTO_BUDGET_S``, and never past ``deadline``."""
    budget = time.time() + min(AUTO_BUDGET_S, max(1.0, AUTO_SHARE * spent))
    return budget if deadline is None else min(deadline, budget)


def _objective(enc: HappeningEncoder, n: int, metric: ir.Metric) -> Any:
    if metric.expr is None:
        return enc.happenings[n].time
    state = enc.happenings[n].state_out
    assert state is not None
    return enc.conds.value(metric.expr, state)


def _current(report: ValidationReport, metric: ir.Metric) -> Any:
    if metric.expr is None:
        return report.end_time
    return value(metric.expr, report.final_state)


def _as_fraction(number: Any) -> Fraction:
    if isinstance(number, (Fraction, int)):
        return Fraction(number)
    return Fraction(float(number)).limit_denominator(10**9)  # an algebraic value
