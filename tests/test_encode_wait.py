"""Waiting points: happening 0 may start at a happening of the empty plan.

The fixture ``drain`` (``tests/fixtures/wait/``): two tanks drain, an event marks the
first one empty at 2, the second is empty at 5; ``seal`` needs both empty, ``plug``
must come before time 1.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao.encode_wait import HORIZON, empty_run, rational_above, waiting_points
from smtplan_amao.encoding_config import EncodingConfig, get_preset
from smtplan_amao.errors import InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep
from smtplan_amao.planner import plan_task
from smtplan_amao.roots import compare
from smtplan_amao.validate import simulate, validate

from .conftest import FIXTURES

REPO = Path(__file__).resolve().parent.parent

WAIT = FIXTURES / "wait"
WAITING = EncodingConfig(wait_points=32)
PLAIN = get_preset("no-wait")


def task_of(problem: str):
    return load_task(WAIT / "drain-domain.pddl", WAIT / f"{problem}-problem.pddl")


def test_the_points_are_the_empty_plans_happenings_after_their_events() -> None:
    points = waiting_points(task_of("seal"), 32)
    assert [t for t, _ in points] == [2, 5]
    first, second = (s for _, s in points)
    assert "(a-empty)" in first.true and first.values["(b)"] == 3
    assert second.values["(a)"] == 0 and second.values["(b)"] == 0


def test_the_world_after_a_plan_offers_the_points_after_its_end() -> None:
    task = task_of("plug")
    plan = Plan([PlanStep(Fraction(1, 2), "(plug)")], end_time=Fraction(3))
    run = empty_run(task, 4, plan)
    assert run is not None and any(h.time == Fraction(1, 2) for h in run.happenings)
    assert [t for t, _ in waiting_points(task, 4, run, after=Fraction(3))] == [5]
    assert [t for t, _ in waiting_points(task, 4, run)] == [Fraction(1, 2), 2, 5]


def test_the_limit_bounds_the_points() -> None:
    assert [t for t, _ in waiting_points(task_of("seal"), 1)] == [2]
    assert waiting_points(task_of("seal"), 0) == []


def test_a_plan_that_waits_needs_one_happening_for_the_wait() -> None:
    task = task_of("seal")
    plain = plan_task(task, PLAIN, bounds=range(4))
    waiting = plan_task(task, WAITING, bounds=range(4))
    assert (plain.bound, waiting.bound) == (2, 0)
    assert waiting.plan is not None and validate(task, waiting.plan).valid
    assert [(s.time, s.action) for s in waiting.plan.steps] == [(Fraction(5), "(seal)")]


def test_pysmt_agrees() -> None:
    task = task_of("seal")
    outcome = plan_task(task, WAITING, backend="pysmt", bounds=range(4))
    assert outcome.bound == 0 and outcome.plan is not None and validate(task, outcome.plan).valid


def test_acting_at_time_0_stays_possible() -> None:
    task = task_of("plug")
    outcome = plan_task(task, WAITING, bounds=range(4))
    assert outcome.plan is not None and validate(task, outcome.plan).valid
    assert outcome.plan.steps[0].time == 0 and outcome.plan.steps[0].action == "(plug)"


def test_a_world_at_rest_offers_no_point() -> None:
    task = load_task(
        REPO / "domains/nog-modified.pddl", REPO / "instances/problems/modified/nog/n03-t1.pddl"
    )
    assert waiting_points(task, 32) == []


def mcua_task():
    return load_task(
        REPO / "domains/mcua-modified.pddl",
        REPO / "instances/problems/modified/mcua-0.5/n03-t1.pddl",
    )


def test_a_rest_at_an_irrational_instant_is_offered_just_after_it() -> None:
    """Under uniform acceleration the links come to rest at irrational instants; the
    points in motion there are left out, the last one (all at rest) is rounded up."""
    task = mcua_task()
    report = simulate(task, Plan(end_time=HORIZON), max_happenings=40)
    rest = report.happenings[-2]
    assert not isinstance(rest.time, Fraction) and rest.processes == ()
    points = waiting_points(task, 32)
    assert len(points) == 1
    time, state = points[0]
    assert time == rational_above(rest.time) and compare(time, rest.time) > 0
    assert state == rest.state
    assert all(isinstance(v, Fraction) for v in state.values.values())


def test_rational_above_is_the_least_multiple_of_the_grid() -> None:
    import sympy

    assert rational_above(sympy.sqrt(2)) == Fraction(1415, 1000)
    assert rational_above(Fraction(1, 2)) == Fraction(1, 2)


def test_a_plan_after_an_irrational_rest_validates() -> None:
    task = mcua_task()
    plain = plan_task(task, PLAIN, bounds=range(4))
    waiting = plan_task(task, WAITING, bounds=range(4))
    assert waiting.plan is not None and validate(task, waiting.plan).valid
    assert waiting.bound < plain.bound
    assert min(s.time for s in waiting.plan.steps) >= Fraction(26131, 1000)


def test_the_preset_and_a_negative_count() -> None:
    assert get_preset("default").wait_points == EncodingConfig().wait_points == 64
    assert PLAIN.wait_points == 0
    with pytest.raises(InputError, match="wait_points"):
        EncodingConfig(wait_points=-1)


def test_the_simulation_stops_at_its_budget(monkeypatch: pytest.MonkeyPatch) -> None:
    """A clock that moves one second per reading: the budget of 1.5 s runs out after the
    first happening (at 2), which is kept."""
    import itertools
    import time

    import smtplan_amao.encode_wait as wait

    ticks = itertools.count()
    monkeypatch.setattr(time, "monotonic", lambda: float(next(ticks)))
    monkeypatch.setattr(wait, "BUDGET_S", 1.5)
    assert [t for t, _ in waiting_points(task_of("seal"), 32)] == [2]
    monkeypatch.setattr(wait, "BUDGET_S", 0.0)
    assert waiting_points(task_of("seal"), 32) == []


def test_the_simulation_stops_after_the_configured_budget() -> None:
    task = task_of("seal")
    short = empty_run(task, 32, budget_s=1e-9)  # spent before the first happening ends
    assert short is not None and short.failure is not None and short.failure.kind == "budget"
    assert waiting_points(task, 32, short) == []
    assert plan_task(task, EncodingConfig(), bounds=range(4)).waiting_points == 2
    assert plan_task(task, EncodingConfig(wait_budget_s=1e-9), bounds=range(4)).waiting_points == 0
    with pytest.raises(InputError):
        EncodingConfig(agenda_wait_s=0)
