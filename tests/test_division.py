"""Division by a fluent that only discrete effects change (the fixture ``haul``: speed
is power divided by load). Each quotient is constant on an interval, so flows stay
polynomial in time; a quotient by zero has no value, and a condition reading it is false
(the guard ``divisor != 0`` comes first), as for an undefined fluent. The fixture
``tank``: a divisor that flows, taken at one instant (an action, the goal); ``watched``:
one in an event's guard, refused."""

from __future__ import annotations

from fractions import Fraction

import pytest

from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import UnsupportedFeature
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES

HAUL = FIXTURES / "division"


def _task(problem: str = "haul"):
    return load_task(HAUL / "haul-domain.pddl", HAUL / f"{problem}-problem.pddl")


@pytest.mark.parametrize(
    ("plan", "reason"),
    [
        ("haul-valid", None),
        ("haul-halt-early", "(>= (pos)*1/((load)) 4)"),
        ("haul-no-load", "(!= (load) 0)"),
    ],
)
def test_the_validator_decides_plans_with_quotients(plan: str, reason: str | None) -> None:
    report = validate(_task(), read_plan(HAUL / f"{plan}.plan"))
    if reason is None:
        assert report.valid
    else:
        assert not report.valid and report.failure is not None
        assert report.failure.kind == "precondition"
        assert report.failure.condition == reason


@pytest.mark.parametrize("backend", ["z3", "pysmt"])
@pytest.mark.parametrize("problem", ["haul", "haul-split"])
def test_the_planner_finds_a_plan_the_validator_accepts(backend: str, problem: str) -> None:
    task = _task(problem)
    out = plan_task(task, EncodingConfig(), backend=backend, bounds=range(0, 5))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert validate(task, out.plan).valid
    assert out.bound is not None and out.bound <= 3  # the shipped valid plan has 4 happenings


def _tank():
    return load_task(HAUL / "tank-domain.pddl", HAUL / "tank-problem.pddl")


@pytest.mark.parametrize(("plan", "valid"), [("tank-valid", True), ("tank-early", False)])
def test_a_quotient_by_a_flowing_fluent_is_taken_at_the_instant(plan: str, valid: bool) -> None:
    """An action's precondition and effect and the goal are evaluated at one instant, so
    their divisors may flow (``(/ (clock) (level))`` while the tank fills)."""
    report = validate(_tank(), read_plan(HAUL / f"{plan}.plan"))
    assert report.valid == valid
    if valid:
        assert report.final_state.values["(per-unit)"] == Fraction(3, 7)
    else:
        assert report.failure.condition == "(>= (level)*1/(1 + (clock)) 3/2)"


@pytest.mark.parametrize("backend", ["z3", "pysmt"])
def test_the_planner_plans_with_a_quotient_by_a_flowing_fluent(backend: str) -> None:
    task = _tank()
    out = plan_task(task, EncodingConfig(), backend=backend, bounds=range(0, 4))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert validate(task, out.plan).valid


def test_a_quotient_by_a_flowing_fluent_in_a_watched_guard_is_refused() -> None:
    with pytest.raises(UnsupportedFeature, match="in the guard of a divisor of event mark"):
        load_task(HAUL / "watched-domain.pddl", HAUL / "watched-problem.pddl")


def test_scale_down_by_zero_is_no_step_of_a_plan() -> None:
    """``(scale-down (x) (r))`` with ``r = 0`` has no value: halving before the factor
    is set fails its precondition, and the planner sets it first (was: the planner's
    model halved first and the validator rejected it, an internal error)."""
    task = load_task(HAUL / "halve-domain.pddl", HAUL / "halve-problem.pddl")
    first = validate(task, read_plan(HAUL / "halve-first.plan"))
    assert first.failure is not None and first.failure.kind == "precondition"
    assert first.failure.condition == "(!= (r) 0)"
    out = plan_task(task, EncodingConfig(), bounds=range(0, 4))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert [s.action for s in out.plan.steps] == ["(set-factor)", "(halve)"]
