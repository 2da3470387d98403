"""The cone of influence keeps what can matter to the goal, and what the validator can
fail on elsewhere: an atom that an event and a process's Boolean effect both write."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from smtplan_amao import ir
from smtplan_amao.encode_cone import cone_of_influence
from smtplan_amao.pipeline import load_task
from smtplan_amao.poly import Poly

DOMAIN = """
(define (domain fight)
 (:requirements :fluents :time)
 (:predicates (on) (falling) (idle))
 (:functions (h) (x))
 (:action go :parameters () :precondition (not (on)) :effect (on))
 (:process run :parameters () :precondition (on) :effect (increase (x) (* #t 1)))
 (:process fall :parameters () :precondition (> (h) 0)
  :effect (and (decrease (h) (* #t 1)) (falling)))
 (:event land :parameters () :precondition (and (falling) (<= (h) 0))
  :effect (not (falling)))
 (:event rest :parameters () :precondition (and (not (idle)) (<= (h) 0))
  :effect (idle)))
"""
PROBLEM = """
(define (problem p) (:domain fight)
 (:init (= (h) 3) (= (x) 0))
 (:goal (>= (x) 5)))
"""


def _task(tmp_path: Path):
    (tmp_path / "d.pddl").write_text(DOMAIN)
    (tmp_path / "p.pddl").write_text(PROBLEM)
    return load_task(tmp_path / "d.pddl", tmp_path / "p.pddl")


def test_cone_drops_what_cannot_matter(tmp_path: Path) -> None:
    cone = cone_of_influence(_task(tmp_path))
    assert {a.name for a in cone.actions} == {"(go)"}
    assert "(x)" in cone.fluents and "(on)" in cone.atoms
    assert "(idle)" not in cone.atoms  # written by an event only: no fight, dropped
    assert "(rest)" not in {e.name for e in cone.events}


def test_cone_keeps_an_atom_an_event_and_a_process_fight_over(tmp_path: Path) -> None:
    """The goal reads only ``x``, but ``fall`` sets ``falling`` while ``land`` clears it:
    such a pair can livelock, which the validator sees, so the encoding must too."""
    cone = cone_of_influence(_task(tmp_path))
    assert "(falling)" in cone.atoms and "(h)" in cone.fluents
    assert "(land)" in {e.name for e in cone.events}
    (fall,) = [p for p in cone.processes if p.name == "(fall)"]
    assert fall.effects and fall.rates


def test_an_operator_the_cone_keeps_whole_is_the_same_object(tmp_path: Path) -> None:
    """What is memoised on an operator (the names it reads, its compiled precondition)
    then serves every search's cone; one that loses a rate is a new operator."""
    task = _task(tmp_path)
    cone = cone_of_influence(task)
    (go,) = cone.actions
    assert go is task.action("(go)")
    assert all(any(p is q for q in task.processes) for p in cone.processes)
    (run,) = [p for p in task.processes if p.name == "(run)"]
    both = replace(run, rates=(*run.rates, replace(run.rates[0], fluent="(h)")))
    wide = replace(task, processes=(both, *task.processes[1:]))
    (kept,) = [p for p in cone_of_influence(wide).processes if p.name == "(run)"]
    assert kept is both  # (h) is in the cone (``fall`` sets the fought-over flag)
    narrow = replace(wide, goal=ir.Compare(">=", Poly.var("(x)") - 5), events=())
    (cut,) = [p for p in cone_of_influence(narrow).processes if p.name == "(run)"]
    assert cut is not both and [r.fluent for r in cut.rates] == ["(x)"]
