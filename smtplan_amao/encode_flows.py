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
from .ir import GroundProcess, RateTerm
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
        f"a chain of flows deeper than {max_degree} (max_taylor_degree)",
        found=str(g),
        hint="raise max_taylor_degree in the encoding preset",
    )


def check_polynomial(processes: tuple[GroundProcess, ...]) -> None:
    """Flows are polynomial in time exactly when no fluent's rate depends, through the
    chain of rates, on that fluent itself (x' = -k x is exponential, v' = -c v^2 is
    not polynomial, a rotation x' = y, y' = -x is trigonometric): name such a cycle."""
    reads: dict[str, list[tuple[str, RateTerm, GroundProcess]]] = {}
    for proc in processes:
        for term in proc.rates:
            for var in sorted(term.rate.variables()):
                reads.setdefault(term.fluent, []).append((var, term, proc))
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(f: str, path: list[tuple[str, RateTerm, GroundProcess]]) -> None:
        state[f] = 1
        for var, term, proc in reads.get(f, []):
            step = [*path, (f, term, proc)]
            if state.get(var) == 1:
                _cycle(step[next(i for i, s in enumerate(step) if s[0] == var) :])
            if var in reads and not state.get(var):
                visit(var, step)
        state[f] = 2

    for fluent in sorted(reads):
        if not state.get(fluent):
            visit(fluent, [])


def _cycle(steps: list[tuple[str, RateTerm, GroundProcess]]) -> None:
    names = " <- ".join(f for f, _, _ in steps) + f" <- {steps[0][0]}"
    first = steps[0]
    raise UnsupportedFeature(
        "a continuous flow that is not polynomial in time (a rate depends on the fluent it"
        f" changes: {names}; in {first[2].name})",
        position=first[1].pos,
        found=f"the rate {first[1].rate} of {first[0]}",
    )


def tau_degree(poly: Poly) -> int:
    return max((e for m in poly.terms for v, e in m if v == TAU), default=0)


def tau_derivative(poly: Poly) -> Poly:
    return poly.derivative(TAU)


def at_tau(poly: Poly, value: Poly) -> Poly:
    return poly.substitute({TAU: value})
