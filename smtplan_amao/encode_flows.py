"""Closed-form flows: the motion of a fluent over an interval as a polynomial of its duration.

The vector field is ``F(f) = sum_p act_p * rate_{p,f}``, where ``act_p`` is a 0/1 symbol
(``@act:<process>``) standing for "process p is active on this interval". A polynomial
``g`` over fluents moves as its Taylor series ``g(tau) = sum_k D^k(g) tau^k / k!`` with
``D(g) = sum_f dg/df * F(f)`` (the Lie derivative). For constant rates the series stops
at k = 1 (linear motion); chained flows (speed' = a, angle' = speed) stop at the length of
the chain; a flow whose series does not stop (exponential motion) is unsupported.
"""

from __future__ import annotations

from fractions import Fraction
from math import factorial

from .errors import UnsupportedFeature
from .ir import GroundProcess
from .poly import Monomial, Poly

ACT = "@act:"
TAU = "@tau"


def act_symbol(process: GroundProcess) -> str:
    return ACT + process.name


def vector_field(processes: tuple[GroundProcess, ...]) -> dict[str, Poly]:
    """``F(f)`` for every fluent that some process moves."""
    field: dict[str, Poly] = {}
    for proc in processes:
        act = Poly.var(act_symbol(proc))
        for term in proc.rates:
            field[term.fluent] = field.get(term.fluent, Poly()) + act * term.rate
    return {f: reduce_acts(p) for f, p in sorted(field.items()) if p.terms}


def _reduce_monomial(mono: Monomial) -> Monomial:
    return tuple((v, 1 if v.startswith(ACT) else e) for v, e in mono)


def reduce_acts(poly: Poly) -> Poly:
    """Activity symbols are 0/1, so ``act^k = act``."""
    terms: dict[Monomial, Fraction] = {}
    for mono, coeff in poly.terms.items():
        key = _reduce_monomial(mono)
        terms[key] = terms.get(key, Fraction(0)) + coeff
    return Poly(terms)


def lie_derivative(g: Poly, field: dict[str, Poly]) -> Poly:
    """``D(g)``: the time derivative of ``g`` along the field."""
    total = Poly()
    for var in sorted(g.variables()):
        if var in field:
            total = total + g.derivative(var) * field[var]
    return reduce_acts(total)


def trajectory(g: Poly, field: dict[str, Poly], max_degree: int) -> Poly:
    """``g(tau)`` over an interval: a polynomial in ``@tau``, the fluents at its start and acts."""
    result = g
    term = g
    tau = Poly.var(TAU)
    for k in range(1, max_degree + 2):
        term = lie_derivative(term, field)
        if not term.terms:
            return result
        if k > max_degree:
            break
        result = result + term * tau**k * Fraction(1, factorial(k))
    raise UnsupportedFeature(
        "a continuous flow that is not polynomial in time (or deeper than the chain limit)",
        found=str(g),
        hint="raise max_taylor_degree in the encoding preset for longer chains",
    )


def tau_degree(poly: Poly) -> int:
    return max((e for m in poly.terms for v, e in m if v == TAU), default=0)


def tau_derivative(poly: Poly) -> Poly:
    return poly.derivative(TAU)


def at_tau(poly: Poly, value: Poly) -> Poly:
    return poly.substitute({TAU: value})
