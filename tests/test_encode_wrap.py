"""Wraps inside an interval (switch ``wrap_in_interval``): which fluents qualify, which
comparisons can notice a wrap, and plans that need one wrap fewer happening; every plan
is checked by the validator."""

from __future__ import annotations

import tempfile
from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao import ir, planner
from smtplan_amao.decode import RejectedModel
from smtplan_amao.encode_cone import cone_of_influence
from smtplan_amao.encode_flows import vector_field
from smtplan_amao.encode_wrap import Wrap, find_wraps, transparent
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.poly import Poly

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = Path(__file__).parent / "fixtures" / "planner"
WRAPPING = EncodingConfig(wrap_in_interval=True)
PLAIN = EncodingConfig(wrap_in_interval=False)


def _wraps(domain: str, problem: Path) -> dict[str, Wrap]:
    task = cone_of_influence(load_task(ROOT / "domains" / f"{domain}.pddl", problem))
    return find_wraps(task, vector_field(task.processes), 6)


@pytest.mark.parametrize("formulation", ["modified", "original"])
def test_every_moving_angle_wraps_in_both_formulations(formulation: str) -> None:
    problem = ROOT / "instances/problems" / formulation / "mcu-0.5/n04-t1.pddl"
    task = cone_of_influence(load_task(ROOT / f"domains/mcu-{formulation}.pddl", problem))
    wraps = _wraps(f"mcu-{formulation}", problem)
    assert set(wraps) == set(vector_field(task.processes))
    some = next(iter(wraps.values()))
    assert (some.lo, some.hi, some.period) == (0, 360, 360)
    assert some.up is not None and some.down is not None
    token = ("(wrap-ready " + some.fluent[len("(angle ") :], True)
    expected = {token} if formulation == "modified" else set()
    assert set(some.tokens) == expected


def test_accelerated_angles_do_not_qualify() -> None:
    """Under MCUA the vertical angles move quadratically: only the horizontal ones wrap."""
    problem = ROOT / "instances/problems/modified/mcua-0.5/n04-t1.pddl"
    wraps = _wraps("mcua-modified", problem)
    assert wraps and all(name.endswith(" h)") for name in wraps)


def _counter_task(extra_effect: str = "", token_reader: str = "") -> ir.Task:
    domain = f"""
    (define (domain dial) (:requirements :fluents :time)
     (:predicates (on) (ready) (lamp))
     (:functions (x))
     (:action go :parameters () :precondition (not (on)) :effect (on))
     (:process turn :parameters () :precondition (and (on) {token_reader})
      :effect (increase (x) (* #t 1)))
     (:event wrap :parameters () :precondition (and (ready) (> (x) 10))
      :effect (and (assign (x) 0) (not (ready)) {extra_effect}))
     (:event reset :parameters () :precondition (not (ready)) :effect (ready)))"""
    return _load(domain)


def _load(domain: str, goal: str = "(> (x) 1)") -> ir.Task:
    problem = f"(define (problem p) (:domain dial) (:init (ready) (= (x) 5)) (:goal {goal}))"
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "d.pddl").write_text(domain)
        (Path(tmp) / "p.pddl").write_text(problem)
        return load_task(Path(tmp) / "d.pddl", Path(tmp) / "p.pddl")


def test_a_one_way_wrap_with_its_token_qualifies() -> None:
    task = _counter_task()
    wraps = find_wraps(task, vector_field(task.processes), 6)
    assert wraps == {
        "(x)": Wrap(
            "(x)", Fraction(0), Fraction(10), "(wrap)", None, frozenset({("(ready)", True)})
        )
    }


@pytest.mark.parametrize(
    "change", [{"extra_effect": "(lamp)"}, {"token_reader": "(ready)"}], ids=["effect", "reader"]
)
def test_a_wrap_that_does_more_or_a_token_read_elsewhere_does_not_qualify(
    change: dict[str, str],
) -> None:
    task = _counter_task(**change)
    assert find_wraps(task, vector_field(task.processes), 6) == {}


WRAP = Wrap("x", Fraction(0), Fraction(360), "up", "down", frozenset())


@pytest.mark.parametrize(
    ("op", "threshold", "of_event", "up", "down"),
    [
        (">", 0, False, True, False),  # up: true on both sides; down: off at 0 before the event
        ("<", 360, False, False, True),  # up: the raw motion ends it at 360 before the event
        (">", 180, False, False, False),  # inside the range: the jump flips it
        (">", 0, True, False, False),  # an event reads the exact 0 just after an upward wrap
        (">=", 360, True, False, False),  # reset-speed in MCUA: exactly 360 before the wrap
        ("<", 0, True, True, False),  # the downward trigger cannot see an upward wrap
        ("<", 500, True, True, True),  # outside the range: never changes
    ],
)
def test_transparency_of_a_comparison(
    op: str, threshold: int, of_event: bool, up: bool, down: bool
) -> None:
    cmp = ir.Compare(op, Poly.var("x") - threshold)  # type: ignore[arg-type]
    assert transparent(cmp, WRAP, "up", of_event) is up
    assert transparent(cmp, WRAP, "down", of_event) is down


def _best(problem: str, config: EncodingConfig) -> planner.Outcome:
    domain = problem.split("-")[1] + "-" + problem.split("-")[2]
    task = load_task(ROOT / "domains" / f"{domain}.pddl", FIXTURES / f"{problem}.pddl")
    return planner.plan_task(task, config, bounds=range(0, 3), optimize="makespan")


@pytest.mark.parametrize(
    "problem",
    [
        "wrap-nog-modified-up",
        "wrap-nog-modified-down",
        "wrap-nog-original-up",
        "wrap-nog-original-down",
    ],
)
def test_a_wrap_inside_the_interval_gives_the_short_way_round(problem: str) -> None:
    """At bound 1 (start, stop) the default must turn the long way (330 degrees, no
    wrap); carrying the wrap inside the interval turns 20 degrees through 0/360."""
    plain, wrapping = _best(problem, PLAIN), _best(problem, WRAPPING)
    for out in (plain, wrapping):
        assert out.status == "plan" and out.bound == 1 and out.report and out.report.valid
        assert out.optimal is True and not out.rejected
    assert plain.plan.end() == Fraction(33, 2)
    assert wrapping.plan.end() == 1


def test_gravity_keeps_a_happening_at_the_wrap_of_a_free_link() -> None:
    """l1 (free, under gravity) switches from gravity-increase to gravity-decrease when it
    wraps: the encoding must not carry that wrap inside an interval; l2 (grasped) may.
    Every model is validated (none rejected), so the encoding agrees with the validator."""
    task = load_task(
        ROOT / "domains/mcu-modified.pddl", FIXTURES / "wrap-mcu-modified-gravity.pddl"
    )
    wrapping = planner.plan_task(task, WRAPPING, bounds=range(0, 4))
    assert wrapping.status == "plan" and wrapping.report and wrapping.report.valid
    assert not wrapping.rejected


def test_without_the_transparency_check_the_validator_disagrees(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The check matters: blind to gravity's switch at l1's wrap, the encoding claims a
    plan of two happenings for the pinned fixture, which the validator rejects."""
    from smtplan_amao import encode_zero

    task = load_task(ROOT / "domains/mcu-modified.pddl", FIXTURES / "wrap-mcu-modified-pinned.pddl")
    honest = planner.plan_task(task, WRAPPING, bounds=range(0, 2))
    assert honest.status == "no-plan-in-bound" and not honest.rejected
    monkeypatch.setattr(encode_zero, "transparent", lambda *args: True)
    monkeypatch.setattr(encode_zero, "_STATICS", {})  # the honest statics were kept
    with pytest.raises(RejectedModel, match="goal does not hold"):
        planner.plan_task(task, WRAPPING, bounds=range(0, 2))


@pytest.mark.parametrize(
    ("trigger", "effect"),
    [("(>= (x) 10)", "(assign (x) 0)"), ("(> (x) 10)", "(decrease (x) 10)")],
    ids=["non-strict", "decrease"],
)
def test_other_shapes_of_a_wrap_qualify(trigger: str, effect: str) -> None:
    domain = f"""
    (define (domain dial) (:requirements :fluents :time)
     (:predicates (on)) (:functions (x))
     (:action go :parameters () :precondition (not (on)) :effect (on))
     (:process turn :parameters () :precondition (on) :effect (increase (x) (* #t 1)))
     (:event wrap :parameters () :precondition {trigger} :effect {effect}))"""
    task = _load(domain, "(and (>= (x) 1) (<= (x) 2))")
    wraps = find_wraps(task, vector_field(task.processes), 6)
    assert wraps["(x)"] == Wrap("(x)", Fraction(0), Fraction(10), "(wrap)", None, frozenset())
    plain = planner.plan_task(task, PLAIN, bounds=range(0, 4))
    wrapping = planner.plan_task(task, WRAPPING, bounds=range(0, 4))
    assert (plain.bound, wrapping.bound) == (2, 1)  # go at 0; the wrap at 5 inside
    assert all(out.report and out.report.valid for out in (plain, wrapping))


def test_encoders_of_equal_operators_share_their_statics() -> None:
    """A goal agenda's searches encode equal operators from other initial states: the
    trajectories and wraps are computed once; other operators get their own."""
    from dataclasses import replace

    from smtplan_amao.encode_zero import _statics

    task = load_task(ROOT / "domains/mcu-modified.pddl", FIXTURES / "wrap-mcu-modified-pinned.pddl")
    field = vector_field(task.processes)
    other = replace(task, init_values={**task.init_values}, goal=ir.TRUE)
    rebuilt = replace(task, events=tuple(replace(e) for e in task.events))  # equal, not same
    first = _statics(task, field, WRAPPING)
    assert _statics(other, field, WRAPPING) is first
    assert _statics(rebuilt, field, WRAPPING) is first
    fewer = replace(task, events=task.events[1:])
    assert _statics(fewer, field, WRAPPING) is not first
