"""Simulating on from a checkpoint gives the report of a simulation from the start."""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, read_plan
from smtplan_amao.plan_trim import _checkpoint
from smtplan_amao.validate import validate

ROOT = Path(__file__).resolve().parent.parent
CASES = [  # gravity settles for minutes before the first action: many happenings before it
    ("domains/mcu-modified.pddl", "modified/mcu-1/n04-t2", "mcu-1/n04-t2"),
    ("domains/mcu-original.pddl", "original/mcu-0.5/n03-t1", "mcu-0.5/n03-t1"),
    ("domains/nog-modified.pddl", "modified/nog/n05-t3", "nog/n05-t3"),
]


def _summary(report):
    failure = report.failure and (report.failure.kind, report.failure.time)
    trace = [(h.time, h.actions, h.events, h.processes, h.state) for h in report.happenings]
    return report.valid, failure, trace, report.final_state


@pytest.mark.parametrize(("domain", "problem", "witness"), CASES)
def test_every_shorter_plan_resumed_is_simulated_as_from_the_start(domain, problem, witness):
    task = load_task(ROOT / domain, ROOT / f"instances/problems/{problem}.pddl")
    plan = read_plan(ROOT / f"instances/witnesses/{witness}.plan")
    report = validate(task, plan)
    assert report.valid and report.checkpoints
    for k, step in enumerate(plan.steps):
        shorter = Plan(steps=plan.steps[:k] + plan.steps[k + 1 :], end_time=plan.end())
        point = _checkpoint(report, shorter, step.time)
        assert point is None or point.instant <= step.time
        resumed = validate(task, shorter, resume=point)
        assert _summary(resumed) == _summary(validate(task, shorter))


def test_the_first_checkpoint_is_after_the_settling() -> None:
    task = load_task(
        ROOT / "domains/mcu-modified.pddl", ROOT / "instances/problems/modified/mcu-1/n04-t2.pddl"
    )
    report = validate(task, read_plan(ROOT / "instances/witnesses/mcu-1/n04-t2.plan"))
    first = report.checkpoints[0]
    assert first.instant == report.plan.steps[0].time
    assert len(first.trace) > 2  # the links came to rest one by one before it
    with pytest.raises(ValueError):  # a plan without a step at the checkpoint's instant
        validate(task, Plan(steps=report.plan.steps[1:], end_time=report.plan.end()), resume=first)
