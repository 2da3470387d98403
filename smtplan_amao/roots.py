"""Exact numbers and exact real-root isolation of univariate polynomials.

A number (:data:`Num`) is a :class:`~fractions.Fraction` whenever it is rational (the
fast path) and an exact sympy expression only when it is irrational (a square root
from a quadratic, or a ``CRootOf`` for higher degree). No float tolerance is ever
used to decide a sign: :func:`exact_sign` first tries a rigorous interval enclosure
(:mod:`.interval_sign`; it settles every number not close to zero), then decides zero
exactly (sympy's own ``is_zero`` or, when undecided, the minimal polynomial) and only
then uses precision-doubling evaluation to tell the sign of a number known to be
non-zero.

A univariate polynomial in the elapsed time ``tau`` is a coefficient list, lowest
degree first: ``[c0, c1, c2]`` is ``c0 + c1*tau + c2*tau**2``. Roots: degree 1 by
division; rational quadratics with a square discriminant stay Fraction; other
rational polynomials go to sympy's exact ``real_roots`` (radicals, ``CRootOf``);
quadratics with irrational coefficients use the formula with an exact sign of the
discriminant; higher degree with irrational coefficients goes through the norm
(see :func:`_algebraic_coeff_roots`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from .errors import UnsupportedFeature
from .interval_sign import interval_sign

SYMPY_CACHE_SIZE = 20000


class _LazySympy:
    """sympy, imported on first use: most plans (every linear one) never need it, and
    its import is a third of the planner's start-up time."""

    def __getattr__(self, name: str) -> Any:
        # sympy's caches hold 1000 results by default; an MCUA simulation expands the
        # same radicals across many more (read once, at sympy's import; a value the
        # user set is kept)
        os.environ.setdefault("SYMPY_CACHE_SIZE", str(SYMPY_CACHE_SIZE))
        import sympy as module

        globals()["sympy"] = module
        return getattr(module, name)


sympy: Any = _LazySympy()

Num = Fraction | Any  # Fraction, or an exact irrational sympy expression
Coeffs = Sequence[Num]
_TAU_NAME = "tau"


def normalize(x: Any) -> Num:
    """Canonical exact form: Fraction when rational, else an expanded sympy number."""
    if isinstance(x, Fraction):
        return x
    if isinstance(x, int):
        return Fraction(x)
    if isinstance(x, float):
        raise TypeError(f"float {x!r} reached exact arithmetic")
    x = sympy.sympify(x)
    if x.is_Rational:
        return Fraction(int(x.p), int(x.q))
    expanded = sympy.expand(x)
    if expanded.is_Rational:
        return Fraction(int(expanded.p), int(expanded.q))
    if expanded.has(sympy.CRootOf) and not isinstance(expanded, sympy.CRootOf):
        return _canonical_root(expanded)
    return expanded


def _canonical_root(x: Any) -> Num:
    """An expression over ``CRootOf`` numbers as one root of its minimal polynomial.

    Keeps sums such as ``CRootOf(...) + 2**(1/3)`` (times after several events at
    irrational instants) from growing: the value is replaced by the real root of
    its minimal polynomial that equals it (decided exactly).
    """
    z = sympy.Symbol("z")
    try:
        poly = sympy.Poly(sympy.minimal_polynomial(x, z), z)
    except (NotImplementedError, ValueError, sympy.PolynomialError):
        return x
    if poly.degree() == 1:
        return normalize(-poly.TC() / poly.LC())
    for root in poly.real_roots():
        if exact_sign(root - x) == 0:
            return root
    return x


def is_exact_zero(x: Num) -> bool:
    return exact_sign(x) == 0


def exact_sign(x: Num) -> int:
    """-1, 0 or 1, decided exactly."""
    if isinstance(x, (Fraction, int)):
        return (x > 0) - (x < 0)
    x = sympy.sympify(x)
    if x.is_Rational:
        return (x.p > 0) - (x.p < 0)
    enclosed = interval_sign(x)  # fast and rigorous for numbers not close to zero
    if enclosed is not None:
        return enclosed
    if x.is_zero is None:
        mp = sympy.minimal_polynomial(x, sympy.Symbol("z"))
        if mp.as_poly().degree() == 1 and mp.as_poly().TC() == 0:
            return 0
    elif x.is_zero:
        return 0
    if x.is_positive is True:
        return 1
    if x.is_negative is True:
        return -1
    return _sign_of_nonzero(x)


def _sign_of_nonzero(x: Any) -> int:
    """Sign of a number proven non-zero, by evaluation at increasing precision."""
    for digits in (30, 60, 120, 240, 480, 960):
        approx = x.evalf(digits)
        if approx.is_Number and abs(approx) > sympy.Float(10) ** (-(digits // 2)):
            return 1 if approx > 0 else -1
    raise UnsupportedFeature(f"cannot decide the sign of {x}", found=str(x))


def compare(a: Num, b: Num) -> int:
    """Exact three-way comparison of two numbers."""
    if isinstance(a, Fraction) and isinstance(b, Fraction):
        return (a > b) - (a < b)
    return exact_sign(normalize(a - b))


def to_float(x: Num) -> float:
    return float(x) if isinstance(x, Fraction) else float(sympy.N(x, 20))


def num_str(x: Num) -> str:
    """Exact text: ``3/2`` for rationals, sympy's form (``sqrt(2) + 1``) otherwise."""
    return str(x)


def strip(coeffs: Coeffs) -> list[Num]:
    """Normalise coefficients and drop exact-zero leading terms."""
    out = [normalize(c) for c in coeffs]
    while out and is_exact_zero(out[-1]):
        out.pop()
    return out


def evaluate_at(coeffs: Coeffs, tau: Num) -> Num:
    """Horner evaluation, exact."""
    total: Any = Fraction(0)
    for c in reversed(list(coeffs)):
        total = total * tau + c
    return normalize(total)


def derivative(coeffs: Coeffs) -> list[Num]:
    return [normalize(c * k) for k, c in enumerate(coeffs) if k > 0]


def sign_after(coeffs: Coeffs, tau: Num) -> int:
    """Sign of the polynomial on ``(tau, tau + eps)``: first non-zero derivative at tau."""
    current = strip(coeffs)
    while current:
        s = exact_sign(evaluate_at(current, tau))
        if s != 0:
            return s
        current = strip(derivative(current))
    return 0


def real_roots(coeffs: Coeffs) -> list[Num]:
    """Distinct real roots, ascending; an identically zero polynomial has none."""
    c = strip(coeffs)
    if len(c) <= 1:
        return []
    if len(c) > 2 and is_exact_zero(c[0]):  # a root at 0: the rest has lower degree
        return _sorted_distinct([Fraction(0), *real_roots(c[1:])])
    if len(c) == 2:
        return [normalize(-c[0] / c[1])]
    if all(isinstance(x, Fraction) for x in c):
        return _rational_coeff_roots(c)
    if len(c) == 3:
        return _quadratic_roots(c[0], c[1], c[2])
    return _algebraic_coeff_roots(c)


def _algebraic_coeff_roots(c: list[Num]) -> list[Num]:
    """Degree > 2 with irrational (algebraic) coefficients, exactly.

    With ``theta`` a primitive element of the coefficients' field and ``m`` its
    minimal polynomial, every root of ``q`` is a root of the rational norm
    ``N(tau) = Res_y(q(tau, y), m(y))``; the real roots of ``N`` are isolated
    exactly and kept when ``q`` vanishes there (decided by :func:`exact_sign`).
    """
    y, tau = sympy.Symbol("y"), sympy.Symbol(_TAU_NAME)
    try:
        irrational = list(dict.fromkeys(x for x in c if not isinstance(x, Fraction)))
        from sympy.polys.numberfields import primitive_element

        minpoly, weights = primitive_element(irrational, y)
        theta = sum(w * g for w, g in zip(weights, irrational, strict=True))
        lifted = sum(_in_field(x, theta, y) * tau**k for k, x in enumerate(c))
        norm = sympy.Poly(sympy.resultant(lifted, minpoly.as_expr(), y), tau)
        candidates = [normalize(r) for r in norm.real_roots()]
    except (NotImplementedError, sympy.PolynomialError, ValueError) as exc:
        raise UnsupportedFeature(
            "root isolation of a polynomial with these irrational coefficients",
            found=" + ".join(f"({x})*tau^{k}" for k, x in enumerate(c)),
        ) from exc
    roots = [r for r in candidates if exact_sign(evaluate_at(c, r)) == 0]
    return _sorted_distinct(roots)


def _in_field(x: Num, theta: Any, y: Any) -> Any:
    """``x`` as a rational polynomial in ``y`` standing for ``theta``."""
    if isinstance(x, Fraction):
        return sympy.Rational(x.numerator, x.denominator)
    from sympy.polys.numberfields import to_number_field

    rep = to_number_field(x, theta).coeffs()
    return sympy.Poly(rep, y).as_expr()


def _rational_coeff_roots(c: list[Fraction]) -> list[Num]:
    if len(c) == 3:
        rational = rational_quadratic(c[0], c[1], c[2])
        if rational is not None:
            return rational
    tau = sympy.Symbol(_TAU_NAME)
    expr = sum(sympy.Rational(x.numerator, x.denominator) * tau**k for k, x in enumerate(c))
    roots = sympy.Poly(expr, tau).real_roots()
    return _sorted_distinct([normalize(r) for r in roots])


def discriminant(c0: Any, c1: Any, c2: Any) -> Any:
    """``c1^2 - 4 c2 c0`` of ``c0 + c1 tau + c2 tau^2`` (numbers of any exact kind)."""
    return c1 * c1 - 4 * c2 * c0


def quadratic_formula(c1: Any, c2: Any, root: Any) -> list[Any]:
    """``(-c1 - root) / (2 c2)`` and ``(-c1 + root) / (2 c2)``, ``root`` the square root
    of the discriminant: ascending when ``c2 > 0``, descending when ``c2 < 0``."""
    return [(-c1 - root) / (2 * c2), (-c1 + root) / (2 * c2)]


def rational_quadratic(c0: Fraction, c1: Fraction, c2: Fraction) -> list[Num] | None:
    """Roots when the discriminant is a rational square (else None: irrational)."""
    disc = discriminant(c0, c1, c2)
    if disc < 0:
        return []
    root = _fraction_sqrt(disc)
    if root is None:
        return None
    return _sorted_distinct(quadratic_formula(c1, c2, root))


def _fraction_sqrt(x: Fraction) -> Fraction | None:
    num, den = sympy.integer_nthroot(x.numerator, 2), sympy.integer_nthroot(x.denominator, 2)
    if num[1] and den[1]:
        return Fraction(int(num[0]), int(den[0]))
    return None


def _quadratic_roots(c0: Num, c1: Num, c2: Num) -> list[Num]:
    disc = normalize(discriminant(c0, c1, c2))
    s = exact_sign(disc)
    if s < 0:
        return []
    root = normalize(sympy.sqrt(sympy.sympify(disc)))
    return _sorted_distinct([normalize(x) for x in quadratic_formula(c1, c2, root)])


def _sorted_distinct(values: list[Num]) -> list[Num]:
    ordered: list[Num] = []
    for v in values:
        pos = 0
        while pos < len(ordered) and compare(ordered[pos], v) < 0:
            pos += 1
        if pos < len(ordered) and compare(ordered[pos], v) == 0:
            continue
        ordered.insert(pos, v)
    return ordered
