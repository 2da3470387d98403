"""Exact polynomials and the reciprocal atom of a non-constant divisor."""

from __future__ import annotations

import pickle
from fractions import Fraction

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from smtplan_amao.poly import Poly, Reciprocal

X, Y = Poly.var("(x)"), Poly.var("(y)")


def test_a_reciprocal_is_shared_by_divisors_that_differ_by_a_constant_factor() -> None:
    assert Poly.reciprocal(X * 2) == Poly.reciprocal(X) * Fraction(1, 2)
    assert Poly.reciprocal(X + Y) != Poly.reciprocal(X)


def test_a_quotient_is_evaluated_exactly_and_reads_its_divisors_fluents() -> None:
    quotient = Y * Poly.reciprocal(X * X + 1)
    assert quotient.evaluate({"(x)": Fraction(1, 2), "(y)": Fraction(3)}) == Fraction(12, 5)
    assert quotient.variables() == {"(x)", "(y)"}
    assert not quotient.is_linear() and not Poly.reciprocal(X).is_linear()


def test_division_by_zero_has_no_value() -> None:
    with pytest.raises(ZeroDivisionError):
        Poly.reciprocal(X - 1).evaluate({"(x)": Fraction(1)})


def test_substitution_reaches_inside_a_divisor() -> None:
    quotient = Y * Poly.reciprocal(X)
    assert quotient.substitute({"(x)": Poly.const(4)}) == Y * Fraction(1, 4)
    assert quotient.substitute({"(x)": Y + 1}) == Y * Poly.reciprocal(Y + 1)


def test_the_derivative_by_a_fluent_of_a_divisor_is_refused() -> None:
    quotient = Y * Poly.reciprocal(X)
    assert quotient.derivative("(y)") == Poly.reciprocal(X)
    with pytest.raises(ValueError, match="quotient that depends on it"):
        quotient.derivative("(x)")


def test_a_reciprocal_survives_pickling_for_worker_processes() -> None:
    quotient = Y * Poly.reciprocal(X + 2)
    again = pickle.loads(pickle.dumps(quotient))
    assert again == quotient
    ((atom,), (original,)) = again.reciprocals(), quotient.reciprocals()
    assert isinstance(atom, Reciprocal)
    assert atom.den == original.den == (X + 2).divide_by_constant(Fraction(2))


_VALUES = st.fractions(min_value=-20, max_value=20, max_denominator=7)


@settings(max_examples=60, deadline=None)
@given(a=_VALUES, b=_VALUES, c=_VALUES, y=_VALUES, x=_VALUES)
def test_a_quotient_agrees_with_fraction_division(a, b, c, y, x) -> None:
    den = X * b + Y * c + a
    assume(den.evaluate({"(x)": x, "(y)": y}) != 0 and not den.is_constant())
    quotient = (X * Y + 1) * Poly.reciprocal(den)
    values = {"(x)": x, "(y)": y}
    assert quotient.evaluate(values) == (x * y + 1) / (b * x + c * y + a)
    assert quotient.substitute({"(x)": Poly.const(x)}).evaluate({"(y)": y}) == quotient.evaluate(
        values
    )


@settings(max_examples=80, deadline=None)
@given(k=_VALUES, a=_VALUES, b=st.sampled_from([Fraction(1), Fraction(-1), Fraction(2, 3)]))
def test_a_linear_polynomial_is_evaluated_as_its_terms_say(k, a, b) -> None:
    import sympy

    from smtplan_amao.evaluate import State, value

    poly = X * a + Y * b + k  # a unit coefficient is not applied by the fast path
    assert poly.linear_form() is not None and (X * Y).linear_form() is None
    x, y = Fraction(3, 2), Fraction(-5, 7)
    assert poly.evaluate({"(x)": x, "(y)": y}) == a * x + b * y + k
    assert value(poly, State(frozenset(), {"(x)": x, "(y)": y})) == a * x + b * y + k
    root = sympy.sqrt(2)  # an irrational value of a fluent: exact in sympy
    got = value(poly, State(frozenset(), {"(x)": root, "(y)": y}))
    assert sympy.simplify(got - (sympy.Rational(a) * root + b * y + k)) == 0
