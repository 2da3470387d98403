"""The interval fast path of exact signs: it proves the sign of numbers away from zero,
says nothing about zero, and never disagrees with sympy's exact answer."""

from __future__ import annotations

import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from smtplan_amao.interval_sign import interval_sign
from smtplan_amao.roots import exact_sign

X = sympy.Symbol("x")


def test_signs_of_radicals_and_roots_away_from_zero() -> None:
    assert interval_sign(sympy.sqrt(2) - sympy.Rational(141, 100)) == 1
    assert interval_sign(sympy.sqrt(2) - sympy.Rational(142, 100)) == -1
    nested = sympy.sqrt(3 + sympy.sqrt(5)) - sympy.Rational(229, 100)  # 2.288...
    assert interval_sign(nested) == -1
    root = sympy.CRootOf(X**5 - 3 * X + 1, 1)  # 0.3347...
    assert interval_sign(root - sympy.Rational(1, 3)) == 1
    assert interval_sign(sympy.Rational(1, 3) - root) == -1


def test_zero_and_nearly_zero_are_left_to_the_exact_test() -> None:
    hidden = sympy.sqrt(3 + 2 * sympy.sqrt(2)) - 1 - sympy.sqrt(2)  # zero: 1 + sqrt(2) squared
    assert not hidden.is_Rational
    assert interval_sign(hidden) is None
    assert exact_sign(hidden) == 0
    tiny = sympy.sqrt(2) - sympy.Rational(sympy.floor(sympy.sqrt(2) * 10**90), 10**90)
    assert interval_sign(tiny) is None  # closer than 256 bits can tell
    assert exact_sign(tiny) == 1  # the exact test still decides it


def test_unknown_nodes_decide_nothing() -> None:
    assert interval_sign(sympy.cbrt(2) - 1) is None  # cube roots are not enclosed
    assert interval_sign(sympy.pi - 3) is None


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.integers(-9, 9), st.integers(1, 30)), min_size=1, max_size=4),
    st.integers(-40, 40),
)
def test_agrees_with_sympy_on_sums_of_square_roots(terms, constant) -> None:
    x = sympy.Add(*(c * sympy.sqrt(n) for c, n in terms), sympy.Rational(constant, 3))
    if x.is_Rational:
        return
    fast = interval_sign(x)
    truth = 1 if x.is_positive else -1 if x.is_negative else 0
    assert fast in (None, truth)
    if truth != 0:
        assert fast == truth  # these are all far from zero at 64 bits
