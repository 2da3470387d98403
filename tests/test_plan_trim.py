"""The trimming post-pass: it drops unneeded steps, keeps needed ones, and every plan it
returns is one the validator accepts."""

from __future__ import annotations

import time
from fractions import Fraction

from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep, read_plan
from smtplan_amao.plan_trim import trim_plan
from smtplan_amao.validate import validate

from .conftest import FIXTURES

SHOW = FIXTURES / "show"


def _task_and_plan():
    task = load_task(SHOW / "amao3-domain.pddl", SHOW / "amao3-problem.pddl")
    return task, read_plan(SHOW / "amao3-valid.plan")


def test_needed_steps_are_kept() -> None:
    task, plan = _task_and_plan()
    report = validate(task, plan)
    assert report.valid
    trimmed, trimmed_report = trim_plan(task, plan, report)
    assert [s.action for s in trimmed.steps] == [s.action for s in plan.steps]
    assert trimmed_report.valid


def test_a_useless_start_at_the_end_and_a_useless_pair_are_dropped() -> None:
    task, plan = _task_and_plan()
    end = plan.end()
    extra = [
        PlanStep(Fraction(2), "(start-decrease l3 l2 v)"),
        PlanStep(Fraction(2), "(stop-decrease l3 l2 v)"),
        PlanStep(end, "(start-decrease l3 l2 h)"),
    ]
    padded = Plan(steps=plan.steps + extra, end_time=end)
    report = validate(task, padded)
    assert report.valid, report.describe()
    trimmed, trimmed_report = trim_plan(task, padded, report)
    assert [s.action for s in trimmed.steps] == [s.action for s in plan.steps]
    assert trimmed.end() == end
    assert validate(task, trimmed).valid and trimmed_report.valid


def test_an_exhausted_budget_returns_the_plan_unchanged() -> None:
    task, plan = _task_and_plan()
    padded = Plan(steps=plan.steps + [PlanStep(plan.end(), "(start-decrease l3 l2 h)")])
    padded.end_time = plan.end()
    report = validate(task, padded)
    trimmed, _ = trim_plan(task, padded, report, budget_s=0.0)
    assert trimmed is padded


def test_an_unneeded_parameterless_durative_action_is_dropped() -> None:
    durative = FIXTURES / "durative"
    task = load_task(durative / "tap-domain.pddl", durative / "tap-problem.pddl")
    plan = read_plan(durative / "tap-valid.plan")  # open-tap [4.5]: fills the goal
    compiled = validate(task, plan).plan  # as A@start / A@end steps
    extra = [PlanStep(Fraction(5), "(drain@start)"), PlanStep(Fraction(10), "(drain@end)")]
    padded = Plan(steps=compiled.steps + extra, end_time=Fraction(11))
    report = validate(task, padded)
    assert report.valid, report.describe()
    trimmed, trimmed_report = trim_plan(task, padded, report)
    assert [s.action for s in trimmed.steps] == [s.action for s in compiled.steps]
    assert trimmed_report.valid


def test_a_validation_that_outlasts_the_budget_is_cut_short(monkeypatch) -> None:
    task, plan = _task_and_plan()
    padded = Plan(steps=plan.steps + [PlanStep(plan.end(), "(start-decrease l3 l2 h)")])
    padded.end_time = plan.end()
    report = validate(task, padded)
    finished = []

    def slow_validate(task, plan, resume=None):  # stands for an exact validation taking minutes
        time.sleep(30)
        finished.append(plan)
        return report

    monkeypatch.setattr("smtplan_amao.plan_trim.validate", slow_validate)
    trimmed, trimmed_report = trim_plan(task, padded, report, budget_s=0.3)
    assert trimmed is padded and trimmed_report is report
    assert not finished


def test_at_rest_a_final_stop_is_kept() -> None:
    """The witness's last stop is not needed for the goal (it holds with the rotation
    still running at the end); at rest (a goal agenda's searches) the stop stays."""
    from pathlib import Path

    from smtplan_amao.plan_trim import _running_at_end

    root = Path(__file__).resolve().parent.parent
    task = load_task(
        root / "domains/nog-modified.pddl", root / "instances/problems/modified/nog/n03-t1.pddl"
    )
    plan = read_plan(root / "instances/witnesses/nog/n03-t1.plan")
    report = validate(task, plan)
    loose, loose_report = trim_plan(task, plan, report)
    kept, kept_report = trim_plan(task, plan, report, at_rest=True)
    assert len(loose.steps) == len(plan.steps) - 1 and _running_at_end(loose_report)
    assert kept.steps == plan.steps and not _running_at_end(kept_report)
