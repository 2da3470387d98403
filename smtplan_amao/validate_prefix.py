"""A plan's run up to its first step is the empty plan's: simulated once, reused.

The planner simulates the empty plan before the search (its happenings are the waiting
points, :mod:`smtplan_amao.encode_wait`); every plan it validates afterwards (the
decoded model, its roundings, the trimming pass) begins with that same run, often a
long exact settling under gravity. :func:`prefix_checkpoint` turns the empty plan's
trace into a checkpoint right before the plan's first steps, from which the validator
simulates on as from the start.
"""

from __future__ import annotations

from . import ir
from .plan import Plan
from .roots import Num, compare
from .simstep import Dynamics, rates_of
from .trace import Checkpoint, ValidationReport
from .validate import MAX_CASCADE, MAX_HAPPENINGS, _Run, _snapshot, _Stop


def prefix_checkpoint(
    task: ir.Task, empty: ValidationReport | None, plan: Plan
) -> Checkpoint | None:
    """The checkpoint before the first steps of ``plan`` on the empty plan's run of
    ``task`` (``empty``), or None when that run stops before them (its budget, too
    many happenings, a violation) or the plan acts at time 0."""
    if empty is None or not plan.steps:
        return None
    first = min(step.time for step in plan.steps)
    if compare(first, 0) <= 0 or compare(empty.end_time, first) < 0:
        return None
    if empty.failure is not None and compare(empty.failure.time, first) <= 0:
        return None
    before = [h for h in empty.happenings if compare(h.time, first) < 0]
    if not before:
        return None
    last = before[-1]
    run = _Run(task, MAX_CASCADE, MAX_HAPPENINGS)
    run.time, run.state = last.time, last.state
    run.dyn = Dynamics(last.processes, rates_of(task, last.processes))
    run.trace = [_snapshot(h) for h in before]
    try:  # nothing happens between the last of them and the first step: one flow
        run.move_to(first)
        happening = run.open_happening()
        run.cascade(happening, final=False)
    except _Stop:
        return None
    run.mark(first)
    return run.checkpoints[-1]


def checkpoint_before(report: ValidationReport, plan: Plan, first: Num) -> Checkpoint | None:
    """The last checkpoint of ``report``'s run before ``first``, or at it if ``plan``
    has a step there: ``plan`` has the steps of the report's plan before ``first`` (a
    step dropped there, or times changed from there on), so its simulation starts at
    that checkpoint (the run before it, often a long settling under gravity, is not
    done again)."""
    kept = any(compare(s.time, first) == 0 for s in plan.steps)
    points = [
        p
        for p in report.checkpoints
        if compare(p.instant, first) < 0 or (kept and compare(p.instant, first) == 0)
    ]
    return points[-1] if points else None
