"""The real roots of a polynomial inside a window ``(low, high]``, deciding the window
before the roots are built.

The validator's next change of the world is the earliest root, over every comparison
that can still change, inside the interval ahead; most roots lie outside it. A rational
quadratic's irrational roots ``p +- q*sqrt(d)`` are placed against rational bounds in
rationals alone (sympy only for a root kept), and a quadratic with irrational
coefficients (MCUA, after an event at an irrational instant) is placed by enclosures
of its unexpanded roots, sympy expanding only the roots kept. Anything an enclosure
leaves undecided goes the exact way of :func:`roots.real_roots`.
"""

from __future__ import annotations

from fractions import Fraction

from . import roots
from .interval_sign import interval_sign
from .roots import (
    Coeffs,
    Num,
    compare,
    discriminant,
    exact_sign,
    is_exact_zero,
    normalize,
    quadratic_formula,
    rational_quadratic,
    real_roots,
    strip,
)


def roots_in(coeffs: Coeffs, low: Num, high: Num | None) -> list[Num]:
    """Distinct real roots ``r`` with ``low < r <= high`` (``high=None``: unbounded)."""
    c = strip(coeffs)
    low, high = normalize(low), None if high is None else normalize(high)
    if len(c) <= 1:
        return []  # a constant (or identically zero) polynomial has no isolated root
    if len(c) == 2 and type(c[0]) is Fraction and type(c[1]) is Fraction:
        root = -c[0] / c[1]  # linear motion (NoG, MCU): the commonest case by far
        return (
            [root] if compare(root, low) > 0 and (high is None or compare(root, high) <= 0) else []
        )
    bounds = [low] if high is None else [low, high]
    rational = all(isinstance(x, Fraction) for x in c)
    if len(c) == 3 and rational and all(isinstance(x, Fraction) for x in bounds):
        exact = rational_quadratic(c[0], c[1], c[2])
        if exact is not None:  # no root, or rational ones
            return [r for r in exact if r > low and (high is None or r <= high)]
        return [  # irrational: decided in rationals; sympy only for the roots kept
            _surd_number(p, q, d)
            for p, q, d in _surd_roots(c[0], c[1], c[2])
            if _surd_sign(p - low, q, d) > 0 and (high is None or _surd_sign(p - high, q, d) <= 0)
        ]
    if len(c) == 3 and not rational and not is_exact_zero(c[0]):
        kept = _quadratic_in(c[0], c[1], c[2], low, high)
        if kept is not None:
            return kept
    return [
        r for r in real_roots(c) if compare(r, low) > 0 and (high is None or compare(r, high) <= 0)
    ]


def _quadratic_in(c0: Num, c1: Num, c2: Num, low: Num, high: Num | None) -> list[Num] | None:
    """The roots in ``(low, high]`` of a quadratic with irrational coefficients, each
    decided by an enclosure before sympy expands it (a root outside the window is never
    expanded); None when an enclosure decides nothing (the caller's exact path)."""
    disc = roots.sympy.sympify(discriminant(c0, c1, c2))
    sign = interval_sign(disc)
    if sign is None:
        return None
    if sign < 0:
        return []
    root = roots.sympy.sqrt(disc)
    ends = quadratic_formula(c1, c2, root)
    if exact_sign(c2) < 0:
        ends.reverse()  # ascending; distinct, as the discriminant is positive
    kept = []
    for end in ends:
        above = interval_sign(roots.sympy.sympify(end - low))
        below = 1 if high is None else interval_sign(roots.sympy.sympify(high - end))
        if above is None or below is None:
            return None
        if above > 0 and below > 0:
            kept.append(normalize(end))
    return kept


Surd = tuple[Fraction, Fraction, Fraction]  # (p, q, d): p + q * sqrt(d), d not a square


def _surd_roots(c0: Fraction, c1: Fraction, c2: Fraction) -> list[Surd]:
    """The roots of a rational quadratic whose roots are irrational (its discriminant
    positive and not a rational square, :func:`roots.rational_quadratic` None), ascending."""
    disc = discriminant(c0, c1, c2)
    p, q = -c1 / (2 * c2), abs(1 / (2 * c2))
    return [(p, -q, disc), (p, q, disc)]


def _surd_sign(a: Fraction, b: Fraction, d: Fraction) -> int:
    """The sign of ``a + b * sqrt(d)`` (``d`` positive, not a rational square)."""
    sa, sb = (a > 0) - (a < 0), (b > 0) - (b < 0)
    if sa == 0 or sb == 0 or sa == sb:
        return sa or sb
    return sa if a * a > b * b * d else sb  # never equal: sqrt(d) is irrational


def _surd_number(p: Fraction, q: Fraction, d: Fraction) -> Num:
    r = roots.sympy.Rational
    return normalize(
        r(p.numerator, p.denominator)
        + r(q.numerator, q.denominator) * roots.sympy.sqrt(r(d.numerator, d.denominator))
    )
