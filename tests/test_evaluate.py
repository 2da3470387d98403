"""The evaluator: values, conditions, simultaneous effects and their conflicts."""

from fractions import Fraction

import pytest
import sympy

from smtplan_amao import ir
from smtplan_amao.evaluate import (
    EffectConflict,
    State,
    UndefinedFluent,
    apply_effects,
    failing_part,
    holds,
    show_condition,
    value,
)
from smtplan_amao.poly import Poly

F = Fraction
A, B = "(a)", "(b)"
S = State(frozenset({"(p)"}), {A: F(3), B: F(1, 2)})
a, b = Poly.var(A), Poly.var(B)


def test_value_exact():
    assert value(a * b + 1, S) == F(5, 2)
    assert isinstance(value(a * b, S), Fraction)


def test_value_undefined_fluent():
    with pytest.raises(UndefinedFluent, match=r"\(c\) has no value"):
        value(Poly.var("(c)"), S)


@pytest.mark.parametrize(
    ("op", "expected"),
    [("<", False), ("<=", True), ("=", True), (">=", True), (">", False), ("!=", False)],
)
def test_compare_at_zero(op, expected):
    assert holds(ir.Compare(op, a - 3), S) is expected


def test_compare_irrational_value():
    state = State(frozenset(), {A: sympy.sqrt(2)})
    assert holds(ir.Compare(">", a * a - 2), state) is False
    assert holds(ir.Compare("=", a * a - 2), state) is True
    assert holds(ir.Compare("<", a - F(1414, 1000)), state) is False


def test_boolean_structure():
    cond = ir.And((ir.Atom("(p)"), ir.Or((ir.Atom("(q)"), ir.Not(ir.Atom("(q)"))))))
    assert holds(cond, S) and not holds(ir.Not(cond), S)
    assert holds(ir.TRUE, S) and not holds(ir.FALSE, S)


def test_effects_read_the_state_before():
    effects = (
        ir.NumericEffect(A, "assign", b),
        ir.NumericEffect(B, "assign", a),
    )
    after = apply_effects(effects, S)
    assert after.values == {A: F(1, 2), B: F(3)}


def test_delete_then_add_and_conditional():
    effects = (
        ir.BoolEffect("(p)", False),
        ir.BoolEffect("(p)", True),
        ir.ConditionalEffect(ir.Atom("(p)"), (ir.BoolEffect("(q)", True),)),
        ir.ConditionalEffect(ir.Atom("(r)"), (ir.BoolEffect("(s)", True),)),
    )
    assert apply_effects(effects, S).true == {"(p)", "(q)"}


def test_increases_add_up_and_scale():
    effects = (
        ir.NumericEffect(A, "increase", Poly.const(2)),
        ir.NumericEffect(A, "decrease", b),
        ir.NumericEffect(B, "scale-up", Poly.const(4)),
    )
    assert apply_effects(effects, S).values == {A: F(9, 2), B: F(2)}
    down = apply_effects((ir.NumericEffect(A, "scale-down", Poly.const(6)),), S)
    assert down.values[A] == F(1, 2)


def test_conflicting_assignments():
    with pytest.raises(EffectConflict, match="two different values"):
        apply_effects((ir.NumericEffect(A, "assign", b), ir.NumericEffect(A, "assign", a)), S)
    same = (ir.NumericEffect(A, "assign", b), ir.NumericEffect(A, "assign", b))
    assert apply_effects(same, S).values[A] == F(1, 2)
    with pytest.raises(EffectConflict, match="assign and"):
        apply_effects((ir.NumericEffect(A, "assign", b), ir.NumericEffect(A, "increase", a)), S)
    with pytest.raises(EffectConflict, match="by zero"):
        apply_effects((ir.NumericEffect(A, "scale-down", Poly.const(0)),), S)


def test_show_and_failing_part():
    cond = ir.And((ir.Atom("(p)"), ir.Compare(">=", a - 360), ir.Atom("(q)")))
    assert show_condition(cond) == "(and (p) (>= (a) 360) (q))"
    assert show_condition(failing_part(cond, S)) == "(>= (a) 360)"
    assert show_condition(ir.Not(ir.Compare("<", Poly.const(0) - a))) == "(not (< -1*(a) 0))"


def test_state_json_and_hash():
    assert S.to_json() == {"true": ["(p)"], "values": {"(a)": "3", "(b)": "1/2"}}
    assert hash(S) == hash(State(frozenset({"(p)"}), {B: F(1, 2), A: F(3)}))
