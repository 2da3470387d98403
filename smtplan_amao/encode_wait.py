"""Waiting points: the happenings of the empty plan, offered as starts of the search.

Until its first action a PDDL+ world moves by its processes and events alone: that is
the empty plan, which the validator simulates exactly. Each of its happenings (a link
of the AMAO object coming to rest under gravity, a wrap) costs the encoding a happening
of its own although nothing is chosen there, and the number of happenings is what makes
a bound dear. With ``wait_points = K`` happening 0 may instead start at any of the
first ``K`` of them: its time and state are the simulated ones, chosen by a one-hot
selection ``wait.k``, so a plan that lets the world settle before acting spends one
happening on the wait. A plan whose first action comes at or after a point offered
needs no more happenings than without the switch.

Only points with rational values are offered (constants keep the formula as it was);
a point at rest reached at an irrational instant (MCUA: a link comes to rest under
uniform acceleration) is offered at a rational instant just after it. The simulation
ends at its first failure (a violated ``:constraint``, a livelock, motion it cannot
simulate exactly), after ``K`` points, after :data:`BUDGET_S` seconds (sympy's exact
roots of high-degree motion can be slow; the only part that depends on the machine), or
when nothing switches any more before :data:`HORIZON`.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction
from typing import Any

from . import ir
from .backend_registry import Backend
from .encode_terms import SymState, smt_name
from .evaluate import State
from .plan import Plan
from .roots import compare, to_float
from .trace import Checkpoint
from .validate import ValidationReport, simulate

Term = Any
HORIZON = Fraction(10**9)  # far beyond any AMAO plan; no happening is simulated after it
GRID = Fraction(1, 1000)  # an irrational instant of rest is offered rounded up to this
BUDGET_S = 5.0  # the simulation stops at its first happening after this (slow exact roots)
# (``wait_budget_s``, and ``agenda_wait_s`` for the searches of a goal agenda)


def empty_run(
    task: ir.Task,
    limit: int,
    plan: Plan | None = None,
    budget_s: float | None = None,
    resume: Checkpoint | None = None,
) -> ValidationReport | None:
    """The empty plan (or the world after ``plan``'s steps) simulated to its first
    ``limit`` happenings after time 0 (within ``budget_s`` seconds, by default
    :data:`BUDGET_S`); None without waiting points or processes. ``resume``: a
    checkpoint of ``plan``'s own validation at its last steps (the run before them is
    not simulated again)."""
    if limit <= 0 or not task.processes:
        return None
    steps = [] if plan is None else list(plan.steps)
    budget = time.monotonic() + (BUDGET_S if budget_s is None else budget_s)
    run = Plan(steps, end_time=HORIZON)
    return simulate(
        task, run, max_happenings=len(steps) + limit + 1, deadline=budget, resume=resume
    )


def waiting_points(
    task: ir.Task, limit: int, report: ValidationReport | None = None, after: Any = 0
) -> list[tuple[Fraction, State]]:
    """The first ``limit`` happenings of the empty plan after time ``after`` (time, state
    after their events), before any failure, with rational values only; ``report`` is the
    empty plan's run if already simulated (or a plan's run continued past its end).
    A point at rest (no process active) at an irrational instant is offered at the next
    multiple of :data:`GRID` (its state holds until an action); one in motion is left out."""
    report = empty_run(task, limit) if report is None else report
    if report is None or limit <= 0:
        return []
    failure = report.failure
    # a failure's happening is not a point; the budget stops after a complete one
    stop = failure.time if failure is not None and failure.kind != "budget" else HORIZON
    points = []
    for happening in report.happenings:
        if compare(happening.time, after) <= 0:
            continue
        if compare(happening.time, stop) >= 0 or len(points) == limit:
            break
        at, state = happening.time, happening.state
        if state is None or not all(isinstance(v, Fraction) for v in state.values.values()):
            continue
        if not isinstance(at, Fraction):
            if happening.processes:
                continue
            at = rational_above(at)
        points.append((at, state))
    return points


def rational_above(x: Any) -> Fraction:
    """The least multiple of :data:`GRID` at or above the exact number ``x``."""
    guess = Fraction(math.floor(to_float(x) / GRID)) * GRID - GRID
    while compare(guess, x) < 0:
        guess += GRID
    return guess


def waiting_start(
    b: Backend,
    task: ir.Task,
    initial: SymState,
    points: list[tuple[Fraction, State]],
    require: Any,
) -> tuple[Term, SymState]:
    """Time and state of happening 0: the initial ones, or those of one waiting point.

    What is the same at every point and at the start stays the constant it was."""
    if not points:
        return b.num(0), initial
    chosen = [b.boolean(smt_name("wait", k + 1)) for k in range(len(points))]
    for k, var in enumerate(chosen):  # at most one point (a ladder, as the action slots)
        if k:
            require(b.implies(var, b.not_(b.or_(chosen[:k]))))

    def pick(at_point: list[Term], start: Term) -> Term:
        term = start
        for var, value in reversed(list(zip(chosen, at_point, strict=True))):
            term = b.ite(var, value, term)
        return term

    start_time = pick([b.num(t) for t, _ in points], b.num(0))
    values: dict[str, Term] = {}
    for name, start in initial.values.items():
        if name in task.atoms:
            truth = [name in s.true for _, s in points]
            if all(t == (name in task.init_true) for t in truth):
                values[name] = start  # the same everywhere: the constant it was
            else:
                values[name] = pick([b.true if t else b.false for t in truth], start)
            continue
        at = [s.values.get(name) for _, s in points]
        if name in task.init_values and all(v == task.init_values[name] for v in at):
            values[name] = start
        else:  # undefined at the start, or assigned at a point: the point's value
            values[name] = pick([start if v is None else b.num(v) for v in at], start)
    return start_time, SymState(values)
