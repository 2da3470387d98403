"""Waiting points: happening 0 may start at a happening of the empty plan.

The fixture ``drain`` (``tests/fixtures/wait/``): two tanks drain, an event marks the
first one empty at 2, the second is empty at 5; ``seal`` needs both empty, ``plug``
must come before time 1.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao.encode_wait import waiting_points
from smtplan_amao.encoding_config import EncodingConfig, get_preset
from smtplan_amao.errors import InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES

REPO = Path(__file__).resolve().parent.parent

WAIT = FIXTURES / "wait"
WAITING = EncodingConfig(wait_points=32)


def task_of(problem: str):
    return load_task(WAIT / "drain-domain.pddl", WAIT / f"{problem}-problem.pddl")


def test_the_points_are_the_empty_plans_happenings_after_their_events() -> None:
    points = waiting_points(task_of("seal"), 32)
    assert [t for t, _ in points] == [2, 5]
    first, second = (s for _, s in points)
    assert "(a-empty)" in first.true and first.values["(b)"] == 3
    assert second.values["(a)"] == 0 and second.values["(b)"] == 0


def test_the_limit_bounds_the_points() -> None:
    assert [t for t, _ in waiting_points(task_of("seal"), 1)] == [2]
    assert waiting_points(task_of("seal"), 0) == []


def test_a_plan_that_waits_needs_one_happening_for_the_wait() -> None:
    task = task_of("seal")
    plain = plan_task(task, EncodingConfig(), bounds=range(4))
    waiting = plan_task(task, WAITING, bounds=range(4))
    assert (plain.bound, waiting.bound) == (2, 0)
    assert waiting.plan is not None and validate(task, waiting.plan).valid
    assert [(s.time, s.action) for s in waiting.plan.steps] == [(Fraction(5), "(seal)")]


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


def test_only_rational_points_are_offered() -> None:
    """Under uniform acceleration a link comes to rest at an irrational instant."""
    task = load_task(
        REPO / "domains/mcua-modified.pddl",
        REPO / "instances/problems/modified/mcua-0.5/n03-t1.pddl",
    )
    for time, state in waiting_points(task, 32):
        assert isinstance(time, Fraction)
        assert all(isinstance(v, Fraction) for v in state.values.values())


def test_the_preset_and_a_negative_count() -> None:
    assert get_preset("wait-points").wait_points == 32
    with pytest.raises(InputError, match="wait_points"):
        EncodingConfig(wait_points=-1)
