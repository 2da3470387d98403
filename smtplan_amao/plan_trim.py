"""Dropping the actions a valid plan does not need: a post-pass checked by the validator.

A model of the bounded encoding may carry actions that change nothing that matters, for
example a start action at the end time, or a start and stop pair whose motion the goal
does not need. Removing a step, or a step together with the next one on the same
objects, is kept only when the validator still accepts the plan, so the pass can only
shorten a plan, never break it. Times and the end time are unchanged.
"""

from __future__ import annotations

import time
from collections.abc import Iterator

from . import ir
from .plan import Plan, PlanStep
from .roots import compare
from .timebox import Expired, timebox
from .validate import ValidationReport, validate
from .validate_prefix import checkpoint_before

MAX_STEPS = 60  # beyond this, the quadratic worst case costs more than it saves
BUDGET_S = 10.0  # a tidier plan is not worth more than this (MCUA validations are slow)


def _objects(step: PlanStep) -> set[str]:
    return set(step.action.strip("()").split()[1:])


def _candidates(steps: list[PlanStep]) -> Iterator[tuple[int, ...]]:
    """Single steps from the last one back, then each step with its next partner: the
    first later step on a common object (a stop for its start, say), or for a step
    without objects the next step without objects (the end of a durative action)."""
    for i in reversed(range(len(steps))):
        yield (i,)
    for i in reversed(range(len(steps))):
        mine = _objects(steps[i])
        for j in range(i + 1, len(steps)):
            theirs = _objects(steps[j])
            if mine & theirs or not (mine or theirs):  # parameterless: the next such step
                yield (i, j)
                break


def _running_at_end(report: ValidationReport) -> frozenset[str]:
    """The processes active after the last happening of the run (until its end)."""
    return frozenset(report.happenings[-1].processes) if report.happenings else frozenset()


def trim_plan(
    task: ir.Task,
    plan: Plan,
    report: ValidationReport,
    deadline: float | None = None,
    budget_s: float = BUDGET_S,
    at_rest: bool = False,
) -> tuple[Plan, ValidationReport]:
    """The plan with every removable step removed (as far as the deadline and the
    budget allow: a validation still running then is cut short), and its report.
    With ``at_rest``, a removal must not leave a process running at the end that the
    plan stopped (a goal agenda's next search starts from that end)."""
    running = _running_at_end(report)
    if len(plan.steps) > MAX_STEPS:
        return plan, report
    stop = time.time() + budget_s
    deadline = stop if deadline is None else min(deadline, stop)
    changed = True
    while changed:
        changed = False
        for drop in _candidates(plan.steps):
            if time.time() >= deadline:
                return plan, report
            steps = [s for k, s in enumerate(plan.steps) if k not in drop]
            shorter = Plan(steps=steps, end_time=plan.end(), source=plan.source)
            resume = checkpoint_before(report, shorter, min(plan.steps[k].time for k in drop))
            try:  # one exact validation can outlast the budget (MCUA, irrational times)
                with timebox(deadline - time.time()):
                    verdict = validate(task, shorter, resume=resume)
            except Expired:
                return plan, report
            if verdict.valid and at_rest and not _running_at_end(verdict) <= running:
                continue
            if verdict.valid:  # its run starts at ``resume``: the checkpoints before it hold
                earlier = [
                    p
                    for p in report.checkpoints
                    if resume and compare(p.instant, resume.instant) < 0
                ]
                verdict.checkpoints[:0] = earlier
                plan, report, changed = shorter, verdict, True
                break
    return plan, report
