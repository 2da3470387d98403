"""Division by a fluent that only discrete effects change (the fixture ``haul``: speed
is power divided by load). Each quotient is constant on an interval, so flows stay
polynomial in time; a quotient by zero has no value, and a condition reading it is false
(the guard ``divisor != 0`` comes first), as for an undefined fluent."""

from __future__ import annotations

import pytest

from smtplan_amao.encoding_config import EncodingConfig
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
