"""Exact root isolation and exact signs: rationals stay Fraction, irrationals exact."""

from fractions import Fraction

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from smtplan_amao.roots import (
    compare,
    exact_sign,
    normalize,
    real_roots,
    sign_after,
)
from smtplan_amao.roots_window import roots_in

F = Fraction
_T = sympy.Symbol("t")


def test_linear_root_is_exact_fraction():
    (root,) = real_roots([F(-1), F(3)])
    assert root == F(1, 3) and isinstance(root, Fraction)


def test_rational_quadratic_fast_path():
    roots = real_roots([F(-1, 4), F(0), F(1)])  # tau^2 - 1/4
    assert roots == [F(-1, 2), F(1, 2)] and all(isinstance(r, Fraction) for r in roots)


def test_double_root_once():
    assert real_roots([F(1), F(-2), F(1)]) == [F(1)]


def test_no_real_roots():
    assert real_roots([F(1), F(0), F(1)]) == []
    assert real_roots([F(5)]) == [] and real_roots([]) == []


def test_irrational_quadratic_is_exact_sqrt():
    roots = real_roots([F(-2), F(0), F(1)])
    expected = [-sympy.sqrt(2), sympy.sqrt(2)]
    assert [sympy.simplify(r - s) for r, s in zip(roots, expected, strict=True)] == [0, 0]
    assert not isinstance(roots[1], Fraction)


def test_cubic_irrational_root_exact():
    (root,) = real_roots([F(-2), F(0), F(0), F(1)])  # tau^3 = 2
    assert sympy.simplify(root**3 - 2) == 0
    assert compare(root, F(125, 100)) > 0 and compare(root, F(126, 100)) < 0


def test_cubic_with_rational_and_irrational_roots():
    # (tau - 1/2)(tau^2 - 3) = tau^3 - tau^2/2 - 3 tau + 3/2
    roots = real_roots([F(3, 2), F(-3), F(-1, 2), F(1)])
    assert len(roots) == 3 and roots[1] == F(1, 2) and isinstance(roots[1], Fraction)
    assert sympy.simplify(roots[2] - sympy.sqrt(3)) == 0


def test_quadratic_with_irrational_coefficients():
    s2 = sympy.sqrt(2)
    roots = real_roots([normalize(-2 * s2), F(0), F(1)])  # tau^2 = 2 sqrt 2
    assert len(roots) == 2 and sympy.simplify(roots[1] ** 4 - 8) == 0


def test_cubic_with_irrational_coefficients_exact():
    # (tau + 2^(1/3))^3 - 2 - 2 = 0  <=>  tau = 4^(1/3) - 2^(1/3)
    c = sympy.cbrt(2)
    coeffs = [normalize(c**3 - 4), normalize(3 * c**2), normalize(3 * c), F(1)]
    (root,) = real_roots(coeffs)
    assert exact_sign(root - (sympy.cbrt(4) - c)) == 0


def test_quartic_with_sqrt_coefficients_keeps_only_true_roots():
    # (tau^2 - 2)(tau - sqrt 3)(tau + 1): roots -sqrt2, -1, sqrt2, sqrt3, not -sqrt3
    s3 = sympy.sqrt(3)
    expr = sympy.expand((_T**2 - 2) * (_T - s3) * (_T + 1))
    coeffs = [normalize(expr.coeff(_T, k)) for k in range(5)]
    roots = real_roots(coeffs)
    expected = [-sympy.sqrt(2), -1, sympy.sqrt(2), s3]
    assert len(roots) == 4
    assert all(exact_sign(r - e) == 0 for r, e in zip(roots, expected, strict=True))


def test_exact_sign_decides_hidden_zero():
    hidden = sympy.sqrt(2) * sympy.sqrt(3) - sympy.sqrt(6)
    assert exact_sign(hidden) == 0
    nested = sympy.sqrt(3 + 2 * sympy.sqrt(2)) - 1 - sympy.sqrt(2)
    assert exact_sign(nested) == 0


def test_exact_sign_close_to_zero():
    tiny = sympy.sqrt(2) - F(141421356237, 100000000000)
    assert exact_sign(tiny) == 1
    assert exact_sign(-tiny) == -1
    assert exact_sign(F(-1, 10**30)) == -1


def test_roots_in_half_open_interval():
    poly = [F(-1), F(0), F(1)]  # roots -1, 1
    assert roots_in(poly, F(0), F(1)) == [F(1)]
    assert roots_in(poly, F(1), F(5)) == []
    assert roots_in(poly, F(-5), None) == [F(-1), F(1)]


def test_sign_after_uses_first_nonzero_derivative():
    # (tau - 1)^2 touches zero at 1 and stays positive
    assert sign_after([F(1), F(-2), F(1)], F(1)) == 1
    # -(tau - 1)^3 crosses zero downwards
    assert sign_after([F(1), F(-3), F(3), F(-1)], F(1)) == -1
    assert sign_after([F(0)], F(3)) == 0


def test_normalize_turns_rational_sympy_into_fraction():
    value = normalize((sympy.sqrt(2) + 1) * (sympy.sqrt(2) - 1))
    assert value == 1 and isinstance(value, Fraction)
    with pytest.raises(TypeError):
        normalize(0.5)


def test_exact_sign_of_crootof_against_radical():
    z = sympy.Symbol("z")
    radical = sympy.sqrt(2) + sympy.cbrt(3)
    poly = sympy.minimal_polynomial(radical, z)
    assert exact_sign(sympy.CRootOf(poly, 1) - radical) == 0
    assert exact_sign(sympy.CRootOf(poly, 0) - radical) == -1


def _filtered(coeffs, low, high):
    """roots_in's definition: the real roots, then the window."""
    return [
        r
        for r in real_roots(coeffs)
        if compare(r, low) > 0 and (high is None or compare(r, high) <= 0)
    ]


_RATIONAL = st.fractions(min_value=-20, max_value=20, max_denominator=12)


@settings(max_examples=150, deadline=None)
@given(_RATIONAL, _RATIONAL, _RATIONAL.filter(bool), _RATIONAL, st.none() | _RATIONAL)
def test_roots_in_rational_quadratic_as_defined(c0, c1, c2, low, high):
    """The surd path (decided in rationals) keeps exactly the roots of the window."""
    got = roots_in([c0, c1, c2], low, high)
    want = _filtered([c0, c1, c2], low, high)
    assert len(got) == len(want)
    assert all(compare(a, b) == 0 for a, b in zip(got, want, strict=True))


@settings(max_examples=150, deadline=None)
@given(_RATIONAL, _RATIONAL, _RATIONAL, st.none() | _RATIONAL, st.booleans())
def test_roots_in_linear_and_constant_as_defined(c0, c1, low, high, padded):
    """The linear path (a root and two comparisons), with a zero leading term or none."""
    coeffs = [c0, c1, F(0)] if padded else [c0, c1]
    assert roots_in(coeffs, low, high) == _filtered(coeffs, low, high)
    if c1:
        assert roots_in(coeffs, -c0 / c1 - 1, -c0 / c1) == [-c0 / c1]  # the window's closed end
        assert roots_in(coeffs, -c0 / c1, None) == []  # its open end


@settings(max_examples=60, deadline=None)
@given(_RATIONAL, _RATIONAL, _RATIONAL, _RATIONAL.filter(bool), _RATIONAL, st.none() | _RATIONAL)
def test_roots_in_irrational_quadratic_as_defined(a, b, c1, c2, low, high):
    """Coefficients in Q(sqrt 2): enclosures decide the window before any expansion."""
    c0 = sympy.Rational(a.numerator, a.denominator) + b * sympy.sqrt(2)
    if b == 0:
        c0 = a
    got = roots_in([c0, c1, c2], low, high)
    want = _filtered([c0, c1, c2], low, high)
    assert len(got) == len(want)
    assert all(compare(x, y) == 0 for x, y in zip(got, want, strict=True))


def test_roots_in_window_keeps_the_irrational_root_inside():
    # tau^2 - 2 on (0, 2]: sqrt(2) only, exact; on (0, 1] none
    assert roots_in([F(-2), F(0), F(1)], F(0), F(2)) == [sympy.sqrt(2)]
    assert roots_in([F(-2), F(0), F(1)], 0, F(1)) == []
    # the same with a negative leading coefficient (roots reversed before the window)
    assert roots_in([F(2), F(0), F(-1)], F(-2), None) == [-sympy.sqrt(2), sympy.sqrt(2)]
    shifted = [sympy.sqrt(2), F(0), F(-1)]  # sqrt(2) - tau^2: roots +-2**(1/4)
    assert roots_in(shifted, F(0), None) == [normalize(sympy.root(2, 4))]


def test_sympy_is_imported_with_a_larger_cache() -> None:
    """The planner's first use of sympy sets its cache size (unless the user did)."""
    import os
    import subprocess
    import sys

    from smtplan_amao.roots import SYMPY_CACHE_SIZE

    probe = (
        "from smtplan_amao.roots import real_roots\n"
        "from fractions import Fraction as F\n"
        "real_roots([F(-2), F(0), F(1), F(1)])\n"
        "import sympy.core.cache as c; print(c.SYMPY_CACHE_SIZE)"
    )
    env = {k: v for k, v in os.environ.items() if k != "SYMPY_CACHE_SIZE"}
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True)
    assert out.stdout.split() == [str(SYMPY_CACHE_SIZE)]
    env["SYMPY_CACHE_SIZE"] = "500"
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True)
    assert out.stdout.split() == ["500"]
