"""Constructs of published PDDL+ benchmarks, on small fixtures written for this project.

Each fixture under ``tests/fixtures/published-style/`` shows, in our own words, one
construct that a published set uses and that the front end once rejected, misread or
crashed on (found by running the published sets; see each test's docstring).
"""

from __future__ import annotations

from fractions import Fraction

import pytest

from smtplan_amao import ir
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import ExitCode, InputError, UnsupportedFeature
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.poly import Poly
from smtplan_amao.validate import validate

from .conftest import FIXTURES

STYLE = FIXTURES / "published-style"


def load(domain: str, problem: str | None = None, warnings: list | None = None):
    return load_task(
        STYLE / f"{domain}-domain.pddl", STYLE / f"{problem or domain}-problem.pddl", warnings
    )


def test_events_on_a_fluent_that_never_has_a_value_are_dropped():
    """AMAO paper files give no angle to the anchor link; its wraparound events read
    an undefined value (comparison false), so they can never fire. Before, the encoder
    planned with them and the validator rejected the plan (internal error, exit 35)."""
    task = load("hinge")
    assert {e.name for e in task.events} == {
        "(wrap-high mid)",
        "(wrap-high tip)",
        "(wrap-low mid)",
        "(wrap-low tip)",
    }
    report = validate(task, read_plan(STYLE / "hinge.plan"))
    assert report.valid, report.describe()
    assert [h.events for h in report.happenings if h.events] == [["(wrap-high mid)"]]


def test_enhsp_constraint_is_an_invariant_checked_between_happenings():
    """ENHSP's sets (linear car, intercept, agile robot, HVAC, descent, Zermelo,
    generator without durative actions) declare state invariants with
    ``(:constraint NAME :parameters () :condition C)``; they used to be rejected."""
    warnings: list = []
    task = load("fence", warnings=warnings)
    assert any("inside_fence" in w.message for w in warnings)
    (event,) = task.events
    assert event.name == "(inside_fence-violated)"
    assert event.effects == (ir.BoolEffect("(invariant-violated)", True),)
    assert ir.Not(ir.Atom("(invariant-violated)")) in task.goal.items
    inside = validate(task, read_plan(STYLE / "fence-inside.plan"))
    assert inside.valid, inside.describe()
    through = validate(task, read_plan(STYLE / "fence-through.plan"))
    assert not through.valid
    assert [(h.time, h.events) for h in through.happenings if h.events] == [
        (4, ["(inside_fence-violated)"])
    ]


def test_constraint_names_never_clash_with_the_domain(write):
    text = (STYLE / "fence-domain.pddl").read_text()
    text = text.replace("(:predicates (ahead)", "(:predicates (invariant-violated) (ahead)")
    domain = write("d.pddl", text)
    task = load_task(domain, STYLE / "fence-problem.pddl")
    assert task.events[0].effects == (ir.BoolEffect("(invariant-violated-2)", True),)


def test_constraint_without_condition_is_an_input_error(write):
    text = (STYLE / "fence-domain.pddl").read_text()
    text = text.replace(":condition (and (<= (x) (xmax)) (>= (x) 0))", "")
    with pytest.raises(InputError) as info:
        load_task(write("d.pddl", text), STYLE / "fence-problem.pddl")
    assert "constraint without :condition" in str(info.value)
    assert str(info.value).split(" ")[0].endswith("d.pddl:5:3:")
    assert info.value.exit_code == ExitCode.INPUT_ERROR


def test_function_used_with_dash_and_underscore_swapped_is_read_with_a_warning():
    """ENHSP's HVAC domain declares (air-flow ?l) and uses (air_flow ?l) everywhere."""
    warnings: list = []
    task = load("vent", warnings=warnings)
    text = [w.message for w in warnings]
    assert text.count("function 'fan_speed' is not declared; read as the declared 'fan-speed'") == 1
    assert task.init_values["(fan-speed r1)"] == 2
    (warm,) = task.processes
    assert warm.rates == (ir.RateTerm("(heat r1)", Poly.var("(fan-speed r1)")),)


def test_problem_without_domain_reference_names_a_position(write):
    """Found by mutating published problems: the message had no file:line:col."""
    problem = write("p.pddl", "(define (problem fence-2)\n  (:init (= (x) 1)) (:goal (> (x) 2)))")
    with pytest.raises(InputError) as info:
        load_task(STYLE / "fence-domain.pddl", problem)
    assert str(info.value).startswith(f"{problem}:1:1: error: missing (:domain NAME)")


def test_continuous_effect_inside_when_splits_the_process(write):
    """It used to be refused (with its place); now the process runs one variant per
    truth of the condition (``split_rates``)."""
    text = (STYLE / "fence-domain.pddl").read_text()
    text = text.replace(
        ":effect (increase (x) (* #t 1)))", ":effect (when (ahead) (increase (x) (* #t 1))))"
    )
    task = load_task(write("d.pddl", text), STYLE / "fence-problem.pddl")
    split = [p for p in task.processes if "[when" in p.name]
    assert [len(p.rates) for p in split] == [1]  # the variant without flow does nothing


def test_timed_initial_literals_happen_at_their_time():
    """Timed initial literals ((at 1280 (end-of-day)) in a published medication
    problem, (at 50 (sunexposure)) in solar rover ones) used to be rejected."""
    warnings: list = []
    task = load("sunrise", warnings=warnings)
    assert sum("timed initial literal" in w.message for w in warnings) == 2
    assert task.init_values["(til-clock)"] == 0
    late = validate(task, read_plan(STYLE / "sunrise.plan"))
    assert late.valid, late.describe()
    assert late.final_state.values["(charge)"] == Fraction(9, 2)
    assert late.final_state.values["(bill)"] == 10
    assert [(h.time, h.events) for h in late.happenings if h.events] == [
        (5, ["(til-at)"]),
        (Fraction(19, 2), ["(til-at-2)"]),
    ]
    early = validate(task, read_plan(STYLE / "sunrise-early.plan"))
    assert not early.valid


def test_timed_initial_literal_at_a_negative_time_is_an_input_error(write):
    text = (STYLE / "sunrise-problem.pddl").read_text().replace("(at 5 (sunny))", "(at -1 (sunny))")
    with pytest.raises(InputError) as info:
        load_task(STYLE / "sunrise-domain.pddl", write("p.pddl", text))
    assert "timed initial literal at a negative time" in str(info.value)
    assert info.value.position is not None


def test_question_mark_and_name_apart_are_one_variable():
    """SMTPlan's Toricelli generator writes '(? g - gen)' and '? duration'."""
    warnings: list = []
    task = load("spaced", warnings=warnings)
    (note,) = [w for w in warnings if "'? name'" in w.message]
    assert "(5 places, the first here)" in note.message
    assert (note.position.line, note.position.col) == (6, 25)
    assert task.action("(pour pail)") is not None
    (flow,) = task.processes
    assert flow.rates == (ir.RateTerm("(water pail)", Poly.const(2)),)


def test_a_lone_question_mark_before_a_list_stays_an_error(write):
    text = (STYLE / "spaced-domain.pddl").read_text().replace("(pouring ? b))", "(pouring ? (b)))")
    with pytest.raises(InputError):
        load_task(write("d.pddl", text), STYLE / "spaced-problem.pddl")


def test_pddl3_preference_in_a_goal_is_named_unsupported(write):
    text = (STYLE / "fence-problem.pddl").read_text()
    text = text.replace(
        "(:goal (>= (x) 4))", "(:goal (and (>= (x) 4) (preference near (<= (x) 4.5))))"
    )
    with pytest.raises(UnsupportedFeature) as info:
        load_task(STYLE / "fence-domain.pddl", write("p.pddl", text))
    assert "preferences (PDDL3)" in str(info.value)
    assert info.value.exit_code == ExitCode.UNSUPPORTED


def test_very_deep_nesting_is_named_not_a_recursion_crash(write):
    """A generated file nesting thousands of lists used to end in RecursionError."""
    depth = 1000
    goal = "(and " * depth + "(>= (x) 4)" + ")" * depth
    text = (STYLE / "fence-problem.pddl").read_text().replace("(>= (x) 4)", goal)
    with pytest.raises(UnsupportedFeature) as info:
        load_task(STYLE / "fence-domain.pddl", write("p.pddl", text))
    assert "lists nested more than 200 deep" in str(info.value)
    assert info.value.position is not None and info.value.position.line == 3


def test_nesting_below_the_limit_still_reads(write):
    depth = 150
    goal = "(and " * depth + "(>= (x) 4)" + ")" * depth
    text = (STYLE / "fence-problem.pddl").read_text().replace("(>= (x) 4)", goal)
    task = load_task(STYLE / "fence-domain.pddl", write("p.pddl", text))
    assert ir.Compare(">=", Poly.var("(x)") - 4) in task.goal.items


def test_huge_power_is_named_instead_of_expanded(write):
    """(^ e n) is expanded into n factors; ENHSP sets use n = 2, so n is capped at 32."""
    text = (
        (STYLE / "fence-problem.pddl").read_text().replace("(>= (x) 4)", "(>= (^ (x) 1000000) 4)")
    )
    with pytest.raises(UnsupportedFeature) as info:
        load_task(STYLE / "fence-domain.pddl", write("p.pddl", text))
    assert "exponent that is not a natural number <= 32" in str(info.value)


def test_a_variable_against_the_word_before_it_starts_a_new_word():
    """'(=?duration 2)' is '=' and '?duration', '(lit?b)' is 'lit' and '?b' (VAL)."""
    warnings: list = []
    task = load("glued", warnings=warnings)
    (note,) = [w for w in warnings if "'word?name'" in w.message]
    assert "(2 places, the first here)" in note.message
    assert (note.position.line, note.position.col) == (10, 17)
    out = plan_task(task, EncodingConfig(), bounds=range(0, 4))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert [s.action for s in out.plan.steps] == ["(switch-on@start b1)", "(switch-on@end b1)"]
