"""Process activity as the validator settles it: rounds from the exact truth.

The fixture ``mutual`` (``tests/fixtures/activity/``): two processes need ``x > 0`` and
both raise ``x``. At ``x = 0`` the pair is a fixpoint of "holds just after now under the
motion it induces", but the validator starts from the exact truth and leaves both off.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from smtplan_amao.decode import RejectedModel
from smtplan_amao.encoding_config import EncodingConfig, get_preset
from smtplan_amao.errors import InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES

ACTIVITY = FIXTURES / "activity"


# the idle world's x can never rise (both processes need it above 0): the still pass
# (``fold_still``) decides that before any formula, so the tests of what the encoding
# makes of the pair do without it
LOOSE = EncodingConfig(fold_still=False)


def task_of(problem: str):
    return load_task(ACTIVITY / "mutual-domain.pddl", ACTIVITY / f"{problem}-problem.pddl")


def test_without_rounds_a_self_sustaining_activation_reaches_the_validator() -> None:
    with pytest.raises(RejectedModel, match="goal does not hold"):
        plan_task(
            task_of("idle"), EncodingConfig(activity_rounds=0, fold_still=False), bounds=range(0, 4)
        )


def test_the_still_pass_finds_no_plan_without_a_model_to_reject() -> None:
    outcome = plan_task(task_of("idle"), EncodingConfig(), bounds=range(0, 4))
    assert outcome.status == "no-plan-in-bound" and outcome.rejected == []


def test_with_equal_preconditions_the_pair_is_one_process_that_cannot_carry_itself() -> None:
    task = task_of("idle")
    rise_b = next(p for p in task.processes if p.name == "(rise-b)")
    same = tuple(replace(p, precondition=rise_b.precondition) for p in task.processes)
    outcome = plan_task(replace(task, processes=same), EncodingConfig(), bounds=range(4))
    assert outcome.status == "no-plan-in-bound"
    assert outcome.rejected == []


@pytest.mark.parametrize("rounds", [1, 2])
def test_rounds_from_the_exact_truth_exclude_it(rounds: int) -> None:
    outcome = plan_task(task_of("idle"), EncodingConfig(activity_rounds=rounds), bounds=range(4))
    assert outcome.status == "no-plan-in-bound"
    assert outcome.rejected == []


@pytest.mark.parametrize("rounds", [1, 2])
def test_a_real_start_is_still_found_and_validates(rounds: int) -> None:
    task = task_of("kick")
    outcome = plan_task(task, EncodingConfig(activity_rounds=rounds), bounds=range(4))
    assert outcome.status == "plan" and outcome.rejected == []
    assert validate(task, outcome.plan).valid
    assert [s.action for s in outcome.plan.steps] == ["(kick)"]


def test_the_preset_names_the_switch() -> None:
    assert get_preset("activity-rounds").activity_rounds == 2


def test_negative_rounds_are_an_input_error() -> None:
    with pytest.raises(InputError, match="activity_rounds"):
        EncodingConfig(activity_rounds=-1)


def test_the_rounds_can_be_added_in_place_to_an_incremental_solver() -> None:
    """What the planner does after the first rejected model: the formula of the bounds
    already built gains the rounds, and the self-sustaining model is gone."""
    from smtplan_amao.backend_registry import make_backend
    from smtplan_amao.encode_activity import settle_from_exact
    from smtplan_amao.encode_happening import HappeningEncoder

    enc = HappeningEncoder(task_of("idle"), LOOSE, make_backend("z3"))
    for _ in range(3):
        enc.extend()
    assert enc.b.check([enc.end_literal(2)], None) == "sat"  # x rises by itself
    assert settle_from_exact(enc, 2) and not settle_from_exact(enc, 2)
    assert enc.b.check([enc.end_literal(2)], None) == "unsat"
    enc.extend()  # later layers have the rounds from the start
    assert enc.b.check([enc.end_literal(3)], None) == "unsat"


def test_by_default_a_rejected_model_switches_the_rounds_on() -> None:
    """After the first rejection no self-sustaining model is left; without the switch
    each one is excluded by its actions alone and the next bound offers another."""
    with pytest.raises(RejectedModel) as once:
        plan_task(task_of("idle"), LOOSE, bounds=range(4))
    with pytest.raises(RejectedModel) as again:
        plan_task(task_of("idle"), replace(LOOSE, rounds_on_rejection=0), bounds=range(4))
    assert len(once.value.rejected) == 1 < len(again.value.rejected)
    task = task_of("kick")
    outcome = plan_task(task, EncodingConfig(), bounds=range(4))
    assert outcome.status == "plan" and validate(task, outcome.plan).valid
