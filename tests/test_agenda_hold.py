"""An agenda search that holds the goals reached: the actions that would move them go."""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

from smtplan_amao import ir
from smtplan_amao.agenda_hold import held_task
from smtplan_amao.encoding_config import get_preset
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task
from smtplan_amao.poly import Poly
from smtplan_amao.still import still_values
from smtplan_amao.validate import validate

from .conftest import FIXTURES

ROOT = FIXTURES.parent.parent
NOG = (ROOT / "domains/nog-modified.pddl", ROOT / "instances/problems/modified/nog/n03-t1.pddl")
MCU = (
    ROOT / "domains/mcu-modified.pddl",
    ROOT / "instances/problems/modified/mcu-0.5/n03-t1.pddl",
)
# n03-t1: l3 is held still by the robot when l2 turns, and l2 turns carry l1 along
# (``affects l2 l1``); at the start l1 h is 87.5, l2 h 88.8


def below(fluent: str, value: int) -> ir.Condition:
    return ir.Compare("<", Poly.var(fluent) - value)


def dropped(part: ir.Task, held: ir.Task) -> set[str]:
    return {a.name for a in part.actions} - {a.name for a in held.actions}


def test_the_turns_that_would_carry_a_reached_goal_go() -> None:
    task = load_task(*NOG)
    held = held_task(task, [below("(angle l2 h)", 90)], [below("(angle l1 h)", 80)])
    assert dropped(task, held) == {"(start-increase l3 l2 h)", "(start-decrease l3 l2 h)"}
    atoms, values = still_values(held)
    assert values["(angle l2 h)"] == Fraction(888, 10)
    assert "(angle l1 h)" not in values  # the group's own link still turns


def test_a_goal_whose_hold_would_keep_the_new_group_still_is_not_held() -> None:
    task = load_task(*NOG)  # every turn that moves l2 carries l1
    held = held_task(task, [below("(angle l1 h)", 90)], [below("(angle l2 h)", 80)])
    assert held is task


def test_a_goal_that_does_not_hold_at_the_start_is_not_held() -> None:
    task = load_task(*NOG)
    held = held_task(task, [below("(angle l2 h)", 80)], [below("(angle l1 h)", 80)])
    assert held is task


def test_the_stop_of_a_turn_running_at_the_start_stays() -> None:
    task = load_task(*MCU)  # l1 turns on h, held by l2: its stop would release l1 to
    busy = {"(in-use)", "(increasing_angle-robot l1 h)"}  # fall (v 134.4, not at rest)
    start = replace(
        task, init_true=(task.init_true | busy) - {"(freetomove l1)", "(freetomove l2)"}
    )
    held = held_task(start, [below("(angle l1 v)", 140)], [below("(angle l3 h)", 200)])
    assert "(stop-increase l2 l1 h)" in {a.name for a in held.actions}


def test_the_holding_agenda_plans_a_suite_problem() -> None:
    for domain, problem in (NOG, MCU):
        task = load_task(domain, problem)
        out = plan_task(task, get_preset("agenda-widen-hold"), time_limit=60)
        assert out.status == "plan" and validate(task, out.plan).valid
