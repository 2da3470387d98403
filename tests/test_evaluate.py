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


def test_compiled_conditions_are_read_as_the_tree_says() -> None:
    import random

    from smtplan_amao.evaluate import State, holds_with

    rng = random.Random(11)
    atoms = [ir.Atom(a) for a in "abc"]
    compares = [ir.Compare(op, Poly.var("x")) for op in ("<", "<=", "=", ">=", ">", "!=")]

    def tree(depth: int) -> ir.Condition:
        if depth == 0 or rng.random() < 0.3:
            return rng.choice([*atoms, *compares, ir.TRUE, ir.FALSE])
        kind = rng.choice(["not", "and", "or"])
        if kind == "not":
            return ir.Not(tree(depth - 1))
        items = tuple(tree(depth - 1) for _ in range(rng.randint(1, 3)))
        return ir.And(items) if kind == "and" else ir.Or(items)

    def plain(cond: ir.Condition, true: frozenset[str], sign: int) -> bool:
        if isinstance(cond, ir.Truth):
            return cond.value
        if isinstance(cond, ir.Atom):
            return cond.name in true
        if isinstance(cond, ir.Compare):
            return {"<": sign < 0, "<=": sign <= 0, "=": sign == 0, ">=": sign >= 0,
                    ">": sign > 0, "!=": sign != 0}[cond.op]  # fmt: skip
        if isinstance(cond, ir.Not):
            return not plain(cond.item, true, sign)
        parts = [plain(c, true, sign) for c in cond.items]
        return all(parts) if isinstance(cond, ir.And) else any(parts)

    for _ in range(300):
        cond = tree(4)
        true = frozenset(a for a in "abc" if rng.random() < 0.5)
        sign = rng.choice([-1, 0, 1])
        state = State(true, {})
        assert holds_with(cond, state, lambda c, s=sign: s) == plain(cond, true, sign)


def test_a_junction_reads_its_items_left_to_right() -> None:
    """An item after the one that decides is not read (a comparison of a fluent with no
    value, or the divisor guards that come first), an item before it is."""
    unknown = ir.Compare(">", Poly.var("(u)"))
    assert holds(ir.And((ir.Atom("(q)"), unknown)), S) is False
    assert holds(ir.Or((ir.Atom("(p)"), unknown)), S) is True
    with pytest.raises(UndefinedFluent):
        holds(ir.And((unknown, ir.Atom("(q)"))), S)
    with pytest.raises(UndefinedFluent):
        holds(ir.And((ir.Atom("(p)"), ir.Compare(">", a), unknown)), S)
