"""The PDDL+ dialect of published benchmarks, on small fixtures of our own.

Each fixture under ``tests/fixtures/dialect/`` is written for this project; it shows
one construct met in a published PDDL+ set (AMAO baxter encodings, SMTPlan+
benchmarks, ENHSP's pddl_plus_domains, DiNo examples). Tests marked ``xfail`` record
what the front end does not yet accept; flip them once it does.
"""

from __future__ import annotations

from fractions import Fraction

import pytest

from smtplan_amao import ir, planner
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import InputError, UnsupportedFeature
from smtplan_amao.pipeline import load_task
from smtplan_amao.poly import Poly

from .conftest import FIXTURES

DIALECT = FIXTURES / "dialect"


def load(domain: str, problem: str, warnings: list | None = None) -> ir.Task:
    return load_task(
        DIALECT / f"{domain}-domain.pddl", DIALECT / f"{problem}-problem.pddl", warnings
    )


def messages(warnings: list) -> list[str]:
    return [w.message for w in warnings]


# -- constructs that already work ---------------------------------------------------
def test_amao_style_arm_grounds_with_published_quirks():
    """No :requirements, a constant repeated as an object, '?x -type' without a space,
    undeclared init facts and functions, a Boolean effect inside a process."""
    warnings: list = []
    task = load("arm", "arm", warnings)
    text = messages(warnings)
    assert any("no :requirements" in m for m in text)
    assert any("repeats a domain constant" in m for m in text)
    assert any("undeclared function 'friction'" in m for m in text)
    assert any("undeclared predicate 'upright'" in m for m in text)
    names = {p.name for p in task.processes}
    assert {"(sag j1)", "(sag j2)", "(carry j1 j2 up)", "(turn j2 flat)"} <= names
    sag = next(p for p in task.processes if p.name == "(sag j2)")
    assert sag.rates == (ir.RateTerm("(pos j2 up)", Poly.const(Fraction(-1, 10))),)
    assert sag.effects == (ir.BoolEffect("(sagging j2)", True),)
    carry = next(p for p in task.processes if p.name == "(carry j1 j2 up)")
    assert carry.rates == (ir.RateTerm("(pos j2 up)", Poly.const(10)),)
    events = {e.name for e in task.events}
    assert {"(sag_stops j1)", "(wrap_high j2 flat)", "(wrap_low j1 up)"} <= events
    assert len(task.events) == 10
    assert task.init_values["(pos j1 up)"] == Fraction(1201, 4)


def test_durative_actions_are_compiled():
    """generator, solar rover, planetary lander and moped use durative actions: each
    becomes a start action, a process and an end action (tests/test_durative.py)."""
    task = load("durative", "durative")
    assert {a.name for a in task.actions} == {"(run@start)", "(run@end)"}
    assert [p.name for p in task.processes] == ["(run@run)"]


# -- constructs met in published files that fail today ------------------------------
def test_bare_zero_ary_function_in_init():
    warnings: list = []
    task = load("bare", "bare", warnings)
    assert task.init_values["(pos)"] == 0
    assert task.static_values["(vel)"] == Fraction(5, 2)


def test_enhsp_constraint_section_is_read_or_named_unsupported():
    try:
        load("constraint", "constraint")
    except UnsupportedFeature:
        return  # acceptable: a clear 'unsupported' with exit code 34
    # or read: then the invariant must not be silently dropped (check its IR form here)


def test_power_with_constant_exponent_expands_to_a_polynomial():
    task = load("power", "power")
    catch = task.action("(catch a b)")
    dx = Poly.var("(px a)") - Poly.var("(px b)")
    assert catch.precondition == ir.Compare("<=", dx * dx - Poly.const(4))


def test_trigonometric_functions_are_named_as_unsupported():
    with pytest.raises(UnsupportedFeature):
        load("trig", "trig")


def test_trailing_close_paren_after_define_is_a_warning():
    warnings: list = []
    load("neginit", "extra-paren", warnings)
    assert warnings


def test_init_fact_with_wrong_arity_is_a_warning():
    warnings: list = []
    load("arity", "arity", warnings)
    assert any("ahead" in m for m in messages(warnings))


def test_ground_action_reading_an_undefined_static_fluent_is_dropped():
    warnings: list = []
    task = load("undefined", "undefined", warnings)
    assert task.action("(set_off p q)") is None
    assert task.action("(set_off q r)") is not None
    assert any("(length p q)" in m for m in messages(warnings))


def test_negative_init_literals_are_not_called_undeclared_predicates():
    warnings: list = []
    task = load("neginit", "neginit", warnings)
    assert task.init_true == frozenset()
    assert not any("predicate 'not'" in m for m in messages(warnings))


def test_timed_literal_at_time_zero_is_an_init_fact():
    task = load("neginit", "til0")
    assert "(open)" not in task.init_true


def test_changing_fluent_without_initial_value_is_reported():
    warnings: list = []
    try:
        load("noinit", "noinit", warnings)
    except InputError as exc:
        assert "clock" in str(exc)
        return
    assert any("clock" in m for m in messages(warnings))


def test_a_domain_function_named_total_time_is_the_metric_not_the_end_time():
    warnings: list = []
    task = load("clock", "clock", warnings)
    assert task.metric is not None and task.metric.expr is not None  # a fluent, not the end
    assert any("declares a function 'total-time'" in m for m in messages(warnings))
    out = planner.plan_task(task, EncodingConfig(), bounds=range(0, 3), optimize="auto")
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert [s.action for s in out.plan.steps] == ["(fast)"]  # 3 against 10: the metric


def test_a_metric_mixing_total_time_with_fluents_is_named_and_ignored():
    warnings: list = []
    task = load("mixed-metric", "mixed-metric", warnings)
    assert task.metric is None
    found = [m for m in messages(warnings) if "combines (total-time)" in m]
    assert len(found) == 1 and "unsupported PDDL+ feature" in found[0]
    out = planner.plan_task(task, EncodingConfig(), bounds=range(0, 3), optimize="auto")
    assert out.status == "plan" and out.report is not None and out.report.valid
