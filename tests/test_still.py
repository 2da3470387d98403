"""The still pass: what keeps its initial value in every run is folded, exactly."""

from __future__ import annotations

from dataclasses import replace

import pytest

from smtplan_amao import ir
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task
from smtplan_amao.poly import Poly
from smtplan_amao.still import Reach, fold_still, still_values
from smtplan_amao.validate import validate

DOMAIN = """(define (domain lamp)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (on) (broken) (armed))
  (:functions (x) (y))
  (:action switch :parameters () :precondition (and (not (on)) (not (broken)))
    :effect (on))
  (:process heat :parameters () :precondition (on) :effect (increase (x) (* #t 1)))
  (:process cool :parameters () :precondition (and (armed) (> (y) 0))
    :effect (decrease (y) (* #t 1)))
  (:event burst :parameters () :precondition (> (x) 10) :effect (broken))
  (:event arm :parameters () :precondition (> (y) 10) :effect (armed)))
"""
PROBLEM = """(define (problem p) (:domain lamp)
  (:init (= (x) 0) (= (y) 5))
  (:goal (and (> (x) 5) (> (y) 4))))
"""


@pytest.fixture
def lamp(write) -> ir.Task:
    return load_task(write("d.pddl", DOMAIN), write("p.pddl", PROBLEM))


def test_what_no_operator_that_may_run_writes_is_still(lamp: ir.Task) -> None:
    atoms, values = still_values(lamp)
    # on and broken may change, x may move; armed needs y above 10, y needs armed
    assert atoms == {"(armed)": False}
    assert values == {"(y)": 5}


def test_without_the_switch_the_lamp_stays_dark(lamp: ir.Task) -> None:
    atoms, values = still_values(lamp, actions=[])
    assert atoms == {"(armed)": False, "(on)": False, "(broken)": False}
    assert values == {"(x)": 0, "(y)": 5}


def test_folding_drops_what_never_runs_and_keeps_the_events(lamp: ir.Task) -> None:
    folded = fold_still(lamp)
    assert [p.name for p in folded.processes] == ["(heat)"]
    assert [e.name for e in folded.events] == ["(burst)"]  # arm can never fire
    assert "(y)" not in folded.fluents and folded.static_values["(y)"] == 5
    assert "(armed)" not in folded.atoms
    assert folded.goal == ir.Compare(">", Poly.var("(x)") - 5)  # y > 4 decided true


def test_conditions_are_read_in_three_values(lamp: ir.Task) -> None:
    reach = Reach(lamp)
    armed, x = ir.Atom("(armed)"), ir.Compare(">", Poly.var("(x)") - 3)
    assert reach.truth(ir.And((armed, x))) is False
    assert reach.truth(ir.Or((armed, x))) is None
    assert reach.truth(ir.Not(armed)) is True
    assert reach.truth(ir.Compare(">", Poly.var("(y)") - 3)) is True


@pytest.mark.parametrize("fold", [True, False])
def test_the_fold_loses_no_plan(lamp: ir.Task, fold: bool) -> None:
    out = plan_task(lamp, EncodingConfig(fold_still=fold), bounds=range(4))
    assert out.status == "plan" and validate(lamp, out.plan).valid
    unreachable = replace(lamp, goal=ir.Compare("<", Poly.var("(y)") - 4))
    out = plan_task(unreachable, EncodingConfig(fold_still=fold), bounds=range(4))
    assert out.status == "no-plan-in-bound"
