"""The continuous step of the validator: a fluent that reaches a threshold at a root is
given the threshold's exact rational value (the same number as the computed one)."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy

from smtplan_amao.poly import Poly
from smtplan_amao.roots import exact_sign, real_roots
from smtplan_amao.simstep import _single_fluent, _snapped

X, Y = Poly.var("x"), Poly.var("y")


def test_a_crossing_fluent_gets_its_threshold() -> None:
    one = sympy.sqrt(3 + 2 * sympy.sqrt(2)) - sympy.sqrt(2)  # 1, written as radicals
    assert not one.is_Rational and exact_sign(one - 1) == 0
    snapped = _snapped({X - 1}, {"x": one, "y": sympy.sqrt(5)})
    assert snapped == {"x": Fraction(1)}
    assert _snapped({2 * X + 3}, {"x": one}) == {"x": Fraction(-3, 2)}


def test_only_single_fluent_linear_expressions_snap() -> None:
    assert _single_fluent(X - 360) == "x"
    assert _single_fluent(X * Y - 1) is None
    assert _single_fluent(X * X - 2) is None
    assert _single_fluent(X + Y) is None
    assert _snapped({X + Y - 1}, {"x": sympy.sqrt(2), "y": 1 - sympy.sqrt(2)}) == {}


def test_a_root_at_zero_is_factored_out() -> None:
    roots = real_roots([Fraction(0), sympy.sqrt(2), Fraction(1)])
    assert roots == [-sympy.sqrt(2), Fraction(0)]


def test_right_limit_signs_follow_the_motion_only_at_zero() -> None:
    from smtplan_amao import ir
    from smtplan_amao.evaluate import State, UndefinedFluent
    from smtplan_amao.simstep import right_signs

    x = Poly.var("x")
    state = State(frozenset(), {"x": Fraction(5), "y": Fraction(1)})
    sign_of = right_signs(state, {"x": Poly.const(-2)})
    assert sign_of(ir.Compare(">", x - 5)) == -1  # at zero: the motion decides
    assert sign_of(ir.Compare(">", x - 3)) == 1  # not at zero: its sign now
    assert sign_of(ir.Compare(">", Poly.var("y") - 1)) == 0  # not moving
    with pytest.raises(UndefinedFluent):  # a rate reading a fluent without a value
        right_signs(state, {"x": Poly.var("z")})


def test_the_boolean_part_is_read_as_the_tree_says() -> None:
    """``maybe``: comparisons unknown, the flags decide where they can (compiled once
    per condition; a conjunction of literals and comparisons read as two set tests)."""
    import random

    from smtplan_amao import ir
    from smtplan_amao.evaluate import State
    from smtplan_amao.simstep import maybe

    rng = random.Random(5)
    atoms = [ir.Atom(a) for a in "abc"]
    leaves = [*atoms, *(ir.Not(a) for a in atoms), ir.Compare(">", Poly.var("x")), ir.TRUE]

    def tree(depth: int) -> ir.Condition:
        if depth == 0 or rng.random() < 0.3:
            return rng.choice([*leaves, ir.FALSE])
        kind = rng.choice(["not", "and", "or", "flat"])
        if kind == "not":
            return ir.Not(tree(depth - 1))
        if kind == "flat":  # the fast path's shape
            return ir.And(tuple(rng.choice(leaves[:-1]) for _ in range(rng.randint(1, 4))))
        items = tuple(tree(depth - 1) for _ in range(rng.randint(1, 3)))
        return ir.And(items) if kind == "and" else ir.Or(items)

    def plain(cond: ir.Condition, true: frozenset[str]) -> bool | None:
        if isinstance(cond, ir.Truth):
            return cond.value
        if isinstance(cond, ir.Atom):
            return cond.name in true
        if isinstance(cond, ir.Compare):
            return None
        if isinstance(cond, ir.Not):
            inner = plain(cond.item, true)
            return None if inner is None else not inner
        parts = [plain(c, true) for c in cond.items]
        decisive = isinstance(cond, ir.Or)
        if decisive in parts:
            return decisive
        return None if None in parts else not decisive

    for _ in range(400):
        cond = tree(3)
        true = frozenset(a for a in "abc" if rng.random() < 0.5)
        assert maybe(cond, State(true, {})) == plain(cond, true), cond
