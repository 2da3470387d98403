"""Simulating on from a checkpoint gives the report of a simulation from the start."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao.encode_wait import empty_run
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep, read_plan
from smtplan_amao.validate import validate
from smtplan_amao.validate_prefix import checkpoint_before, prefix_checkpoint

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
        point = checkpoint_before(report, shorter, step.time)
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


MCUA = ("domains/mcua-modified.pddl", "modified/mcua-0.5/n03-t1", "mcua-0.5/n03-t1")
PREFIX_CASES = [*CASES[:2], MCUA]  # (NoG acts at 0); MCUA: rest at irrational instants


@pytest.mark.parametrize(("domain", "problem", "witness"), PREFIX_CASES)
def test_the_empty_plans_run_starts_a_plan_as_from_the_start(domain, problem, witness):
    task = load_task(ROOT / domain, ROOT / f"instances/problems/{problem}.pddl")
    plan = read_plan(ROOT / f"instances/witnesses/{witness}.plan")
    point = prefix_checkpoint(task, empty_run(task, 64), plan)
    assert point is not None and point.instant == plan.steps[0].time
    resumed = validate(task, plan, resume=point)
    assert _summary(resumed) == _summary(validate(task, plan))
    assert point in resumed.checkpoints  # for the trimming pass


def test_no_prefix_when_the_empty_run_stops_before_the_first_step() -> None:
    task = load_task(
        ROOT / "domains/mcu-modified.pddl", ROOT / "instances/problems/modified/mcu-1/n04-t2.pddl"
    )
    plan = read_plan(ROOT / "instances/witnesses/mcu-1/n04-t2.plan")
    assert prefix_checkpoint(task, empty_run(task, 1), plan) is None  # 2 happenings only
    assert prefix_checkpoint(task, None, plan) is None
    at_zero = Plan(steps=[PlanStep(Fraction(0), plan.steps[0].action)], end_time=Fraction(1))
    assert prefix_checkpoint(task, empty_run(task, 64), at_zero) is None


def test_trimming_keeps_the_checkpoints_before_a_removal(monkeypatch) -> None:
    from smtplan_amao import plan_trim

    task = load_task(
        ROOT / "domains/mcu-modified.pddl", ROOT / "instances/problems/modified/mcu-1/n04-t2.pddl"
    )
    plan = read_plan(ROOT / "instances/witnesses/mcu-1/n04-t2.plan")
    last, first = plan.steps[-1], plan.steps[0].time  # one step at the first instant
    padded = Plan(steps=[*plan.steps, PlanStep(last.time, "(start-increase l2 l1 h)")])
    padded.end_time = plan.end()
    calls = []

    def recording(task, shorter, resume=None):
        calls.append((shorter, resume))
        return validate(task, shorter, resume=resume)

    monkeypatch.setattr(plan_trim, "validate", recording)
    trimmed, trimmed_report = plan_trim.trim_plan(task, padded, validate(task, padded))
    assert len(trimmed.steps) < len(padded.steps) and trimmed_report.valid
    assert len(calls) > 4
    for shorter, resume in calls:  # from the start only when the first step is dropped
        assert resume is not None or all(s.time != first for s in shorter.steps)
    assert _summary(trimmed_report) == _summary(validate(task, trimmed))


@pytest.mark.parametrize(("domain", "problem", "witness"), CASES)
def test_a_rounding_resumed_is_simulated_as_from_the_start(domain, problem, witness):
    from smtplan_amao.decode import _unchanged_until

    task = load_task(ROOT / domain, ROOT / f"instances/problems/{problem}.pddl")
    plan = read_plan(ROOT / f"instances/witnesses/{witness}.plan")
    report = validate(task, plan)
    nudge = Fraction(1, 10**7)
    for k in range(1, len(plan.steps)):  # the steps from k on 1e-7 later
        steps = [
            s if j < k else PlanStep(s.time + nudge, s.action, s.duration)
            for j, s in enumerate(plan.steps)
        ]
        moved = Plan(steps=steps, end_time=plan.end() + nudge)
        point = _unchanged_until(report, plan, moved)
        assert point is None or point.instant < plan.steps[k].time
        resumed = validate(task, moved, resume=point)
        assert _summary(resumed) == _summary(validate(task, moved))
