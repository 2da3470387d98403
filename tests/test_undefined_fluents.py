"""Numeric fluents without an initial value: fine when an effect assigns them before
anything reads them; a model that reads one first is never printed as a plan."""

from __future__ import annotations

import pytest

from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import UnsupportedFeature
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task

DOMAIN = """(define (domain stopwatch) (:requirements :fluents :time)
 (:predicates (on) (done))
 (:functions (c) (total))
 (:action go :parameters () :precondition (not (on)) :effect (and (on) (assign (c) 0)))
 (:process tick :parameters () :precondition (on)
   :effect (and (increase (c) (* #t 1)) (increase (total) (* #t 1))))
 (:action stop :parameters () :precondition (and (on) (>= (c) 2))
   :effect (and (not (on)) (done))))"""


def test_assigned_before_read_is_planned(write) -> None:
    domain = write("d.pddl", DOMAIN)
    problem = write("p.pddl", "(define (problem s1) (:domain stopwatch) (:init (= (total) 0))"
                    " (:goal (done)))")  # fmt: skip
    out = plan_task(load_task(domain, problem), EncodingConfig(), bounds=range(0, 5))
    assert out.status == "plan" and out.report.valid
    assert [s.action for s in out.plan.steps] == ["(go)", "(stop)"]


def test_read_before_any_value_is_named(write) -> None:
    domain = write("d.pddl", DOMAIN)  # (total) flows while on, but has no value
    problem = write("p.pddl", "(define (problem s2) (:domain stopwatch) (:init) (:goal (done)))")
    with pytest.raises(UnsupportedFeature, match="read before it has a value"):
        plan_task(load_task(domain, problem), EncodingConfig(), bounds=range(0, 5))


LEAK = """(define (domain leak) (:requirements :fluents :time)
 (:predicates (open) (done))
 (:functions (heat))
 (:process leak :parameters () :precondition (open)
   :effect (decrease (heat) (* #t (* 0.5 (heat)))))
 (:action finish :parameters () :precondition (< (heat) 1) :effect (done)))"""


def test_an_exponential_flow_is_named_with_its_place(write) -> None:
    domain = write("d.pddl", LEAK)
    problem = write("p.pddl", "(define (problem l1) (:domain leak) (:init (open) (= (heat) 10))"
                    " (:goal (done)))")  # fmt: skip
    task = load_task(domain, problem)
    refuse = EncodingConfig(non_polynomial="refuse")
    with pytest.raises(UnsupportedFeature) as info:
        plan_task(task, refuse, bounds=range(0, 3))
    text = str(info.value)
    assert text.startswith(f"{domain}:5:") and "(heat) <- (heat)" in text and "(leak)" in text
    # by default the leak is kept inactive, and it is active from the start: unsupported
    outcome = plan_task(task, EncodingConfig(), bounds=range(0, 3))
    assert outcome.status == "no-plan-inactive" and outcome.reason == "(leak)"
