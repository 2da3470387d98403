"""The sign of an exact irrational number from a rigorous interval enclosure.

Deciding that a sum of nested radicals and polynomial roots is not zero through sympy's
assumptions or its minimal polynomial can take seconds per number (an MCUA plan's
events at irrational instants, compared during validation, gave 20 s validations).
Most such numbers are far from zero, and an enclosure shows it at once: each node of
the expression is evaluated with mpmath's interval arithmetic (outward rounding, so
the true value lies inside), a polynomial root by sympy's isolating rational bounds.
An enclosure that excludes 0 proves the sign; one that does not decides nothing, and
the caller goes on to the exact test. No float tolerance is involved.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

PRECISIONS = (64, 256)  # bits; a number closer to zero than this is left to the exact test
iv: Any = None  # mpmath's interval context, imported by the first enclosure (about 20 ms
# of every start-up otherwise, and linear problems never have irrational numbers)


def interval_sign(x: Any) -> int | None:
    """-1 or 1 when an enclosure of the sympy number ``x`` excludes 0, else None."""
    global iv
    if iv is None:
        from mpmath import iv
    saved = iv.prec  # mpmath's interval context has one global precision
    try:
        for bits in PRECISIONS:
            iv.prec = bits
            box = _enclose(x, bits)
            if box.a > 0:
                return 1
            if box.b < 0:
                return -1
    except (_NoEnclosure, ZeroDivisionError, ValueError, TypeError):
        return None
    finally:
        iv.prec = saved
    return None


class _NoEnclosure(Exception):
    """A node this evaluator does not enclose (left to the exact test)."""


@lru_cache(maxsize=1 << 16)  # a state's numbers share their radicals: enclosed once
def _enclose(x: Any, bits: int) -> Any:
    if x.is_Rational:
        return iv.mpf(int(x.p)) / iv.mpf(int(x.q))
    if x.is_Add:
        total = iv.mpf(0)
        for arg in x.args:
            total = total + _enclose(arg, bits)
        return total
    if x.is_Mul:
        product = iv.mpf(1)
        for arg in x.args:
            product = product * _enclose(arg, bits)
        return product
    if x.is_Pow:
        return _power(x, bits)
    if type(x).__name__ == "ComplexRootOf" and x.is_real:
        width = _rational(2) ** -(bits + 8)
        mid = x.eval_rational(dx=width, dy=width)
        low, high = _enclose(mid - width, bits), _enclose(mid + width, bits)
        return iv.mpf([low.a, high.b])
    raise _NoEnclosure(type(x).__name__)


def _power(x: Any, bits: int) -> Any:
    base, exp = x.args
    if not exp.is_Rational or exp.q not in (1, 2):
        raise _NoEnclosure("power")
    box = _enclose(base, bits)
    if exp.q == 2:
        if box.a < 0:
            raise _NoEnclosure("square root of a possibly negative number")
        box = iv.sqrt(box)
    n = int(exp.p)
    if n < 0:
        return iv.mpf(1) / box ** (-n)
    return box**n


def _rational(n: int) -> Any:
    import sympy

    return sympy.Rational(n)
