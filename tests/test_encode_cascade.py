"""Event cascades: the activities a Boolean process effect steers are settled again.

The fixture ``flag-steer`` (``tests/fixtures/cascade/``) is the paper's Original gravity
flag in miniature: a process sets a flag that starts another process, which takes a
fluent across a wrap into a state where process activity does not settle. The validator
settles again after every such effect; an encoding that keeps the activities settled
before the effects (``settle_rounds = 0``) meets models the validator rejects.
"""

from __future__ import annotations

import pytest

from smtplan_amao.decode import RejectedModel
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import parse_plan, read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES

CASCADE = FIXTURES / "cascade"


def task_of(problem: str):
    return load_task(CASCADE / "flag-steer-domain.pddl", CASCADE / f"{problem}-problem.pddl")


def test_a_flag_that_steers_motion_is_settled_again_so_no_model_is_rejected() -> None:
    exact = EncodingConfig(settle_rounds=1)
    outcome = plan_task(task_of("flag-steer"), exact, bounds=range(0, 4))
    assert outcome.status == "no-plan-in-bound"
    assert outcome.rejected == [] and outcome.resettled == 0


def test_by_default_the_search_settles_exactly_once_the_validator_rejects_a_model() -> None:
    outcome = plan_task(task_of("flag-steer"), EncodingConfig(), bounds=range(0, 4))
    assert outcome.status == "no-plan-in-bound"  # the exact search's answer stands
    assert outcome.resettled > 0 and outcome.rejected == []


def test_the_validator_finds_the_release_chatters() -> None:
    plan = read_plan(CASCADE / "flag-steer-release.plan")
    report = validate(task_of("flag-steer"), plan)
    assert not report.valid
    assert "does not settle" in report.describe()
    assert validate(task_of("flag-steer-early"), plan).valid


def test_without_settling_again_the_encoding_lets_the_chattering_through() -> None:
    with pytest.raises(RejectedModel, match="does not settle"):
        never = EncodingConfig(settle_rounds=0, settle_on_rejection=False)
        plan_task(task_of("flag-steer"), never, bounds=range(0, 4))


@pytest.mark.parametrize("rounds", [1, 2])
def test_a_plan_that_ends_before_the_chattering_is_found(rounds: int) -> None:
    outcome = plan_task(
        task_of("flag-steer-early"), EncodingConfig(settle_rounds=rounds), bounds=range(0, 4)
    )
    assert outcome.status == "plan" and outcome.bound == 0
    assert outcome.report.valid
    assert [s.action for s in outcome.plan.steps] == ["(release)", "(grab)"]


def test_settle_rounds_must_not_be_negative() -> None:
    with pytest.raises(InputError, match="settle_rounds"):
        EncodingConfig(settle_rounds=-1)


def test_a_part_the_cone_dropped_that_chatters_makes_the_planner_search_the_whole_task() -> None:
    """The goal reads only (free), so the cone of influence drops what chatters; the
    validator rejects every model of the reduced encoding, and the planner searches
    again without the cone: "no plan", not an internal error (planner.plan_task)."""
    task = task_of("flag-steer-free")
    outcome = plan_task(task, EncodingConfig(), bounds=range(0, 3))
    assert outcome.status == "no-plan-in-bound"
    assert outcome.cone_rejected > 0 and outcome.rejected == []
    release = parse_plan("0: (release)\n")
    assert "does not settle" in validate(task, release).describe()
