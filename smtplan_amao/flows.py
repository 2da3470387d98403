"""Closed-form integration of the active processes' rate terms.

While a set of processes is active, each fluent ``x`` has the derivative
``x' = R_x`` (the sum of the rate terms on ``x``; two processes on one fluent
add). With the Lie derivative ``L(f) = sum_x (df/dx) * R_x`` the trajectory is the
Lie series ``x(tau) = sum_k L^k(x) tau^k / k!``. It terminates for chained
constant/linear flows (``speed' = a``, ``angle' = speed`` gives a quadratic in
``tau``). If ``L^k(x)`` is not identically zero within :data:`MAX_DEPTH` steps
(``x' = x`` has ``e^tau`` as solution) the flow has no polynomial closed form and
:class:`~smtplan_amao.errors.UnsupportedFeature` names it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from math import factorial
from typing import Any

from . import ir
from .errors import UnsupportedFeature
from .evaluate import UndefinedFluent
from .poly import Poly, poly_sum
from .roots import Num, evaluate_at, normalize, strip

MAX_DEPTH = 16
Rates = dict[str, Poly]


class UPoly:
    """A univariate polynomial in ``tau`` with exact coefficients (lowest first)."""

    __slots__ = ("coeffs",)

    def __init__(self, coeffs: Sequence[Any]) -> None:
        self.coeffs: list[Num] = strip(coeffs)

    @staticmethod
    def lift(x: Any) -> UPoly:
        return x if isinstance(x, UPoly) else UPoly([x])

    def __add__(self, other: Any) -> UPoly:
        b = UPoly.lift(other).coeffs
        n = max(len(self.coeffs), len(b))
        pad_a = self.coeffs + [Fraction(0)] * (n - len(self.coeffs))
        pad_b = b + [Fraction(0)] * (n - len(b))
        return UPoly([x + y for x, y in zip(pad_a, pad_b, strict=True)])

    __radd__ = __add__

    def __mul__(self, other: Any) -> UPoly:
        b = UPoly.lift(other).coeffs
        if not self.coeffs or not b:
            return UPoly([])
        out: list[Any] = [Fraction(0)] * (len(self.coeffs) + len(b) - 1)
        for i, x in enumerate(self.coeffs):
            for j, y in enumerate(b):
                out[i + j] = out[i + j] + x * y
        return UPoly(out)

    __rmul__ = __mul__

    def __pow__(self, exponent: int) -> UPoly:
        result = UPoly([Fraction(1)])
        for _ in range(exponent):
            result = result * self
        return result

    def at(self, tau: Num) -> Num:
        return evaluate_at(self.coeffs, tau)

    def __repr__(self) -> str:
        return f"UPoly({[str(c) for c in self.coeffs]})"


def active_rates(processes: Iterable[ir.GroundProcess]) -> Rates:
    """Per fluent, the sum of the rate terms of the given (active) processes."""
    collected: dict[str, list[Poly]] = {}
    for proc in processes:
        for term in proc.rates:
            collected.setdefault(term.fluent, []).append(term.rate)
    rates = {f: poly_sum(ps) for f, ps in collected.items()}
    return {f: r for f, r in rates.items() if r != Poly()}


def lie_derivative(f: Poly, rates: Mapping[str, Poly]) -> Poly:
    """``L(f) = sum_x (df/dx) * R_x``."""
    return poly_sum(f.derivative(x) * r for x, r in rates.items() if x in f.variables())


def lie_series(fluent: str, rates: Mapping[str, Poly]) -> list[Poly]:
    """``[x, L(x), L^2(x), ...]`` up to the last non-zero term."""
    terms = [Poly.var(fluent)]
    while True:
        nxt = lie_derivative(terms[-1], rates)
        if nxt == Poly():
            return terms
        if len(terms) > MAX_DEPTH:
            raise UnsupportedFeature(
                f"the flow of {fluent} has no polynomial closed form "
                f"(Lie series does not terminate within {MAX_DEPTH} terms)",
                found=", ".join(f"d{x}/dt = {r}" for x, r in sorted(rates.items())),
            )
        terms.append(nxt)


def check_reads(rates: Rates, values: Mapping[str, Num]) -> None:
    """Raise :class:`UndefinedFluent` if a rate reads a fluent without a value."""
    get = _lookup(values)
    for rate in rates.values():
        for name in rate.variables():
            get(name)


_SERIES: dict[tuple[tuple[str, Poly], ...], list[tuple[str, list[Poly]]]] = {}
_MEMO_SIZE = 4096  # entries of each memo table below, cleared when full


def _series_of(rates: Rates) -> list[tuple[str, list[Poly]]]:
    """Every moving fluent's Taylor coefficients under ``rates`` (the Lie series, its
    k-th term over k!), computed once per set of rates (a simulation meets the same few
    sets of active processes at every step)."""
    key = tuple(sorted(rates.items()))
    found = _SERIES.get(key)
    if found is None:
        if len(_SERIES) >= _MEMO_SIZE:
            _SERIES.clear()
        found = _SERIES[key] = [
            (f, [t.divide_by_constant(Fraction(factorial(k))) for k, t in enumerate(series)])
            for f, series in ((f, lie_series(f, rates)) for f, _ in key)
        ]
    return found


def trajectories(rates: Rates, values: Mapping[str, Num]) -> dict[str, UPoly]:
    """Each moving fluent's value as a polynomial in the elapsed time ``tau``."""
    out: dict[str, UPoly] = {}
    lookup = _lookup(values)
    for fluent, series in _series_of(rates):
        out[fluent] = UPoly([normalize(term.evaluate(lookup)) for term in series])
    return out


def _lookup(values: Mapping[str, Num]) -> Any:
    def get(name: str) -> Num:
        if name not in values:
            raise UndefinedFluent(f"fluent {name} has no value but a process reads it")
        return values[name]

    return get


def along(poly: Poly, traj: Mapping[str, UPoly], values: Mapping[str, Num]) -> UPoly:
    """``poly`` evaluated along the trajectories, as a polynomial in ``tau``."""
    fixed = _lookup(values)
    linear = poly.linear_form()
    if linear is not None:  # the common case, a threshold: coefficient by coefficient
        const, pairs = linear
        coeffs: list[Any] = [const]
        for name, a in pairs:
            path = traj[name].coeffs if name in traj else [fixed(name)]
            coeffs.extend(Fraction(0) for _ in range(len(path) - len(coeffs)))
            for k, x in enumerate(path):
                coeffs[k] = coeffs[k] + a * x
        return UPoly(coeffs)

    def lookup(name: str) -> Any:
        return traj[name] if name in traj else fixed(name)

    return UPoly.lift(poly.evaluate(lookup))


def advance(traj: Mapping[str, UPoly], values: Mapping[str, Num], tau: Num) -> dict[str, Num]:
    """The fluent values after ``tau`` time units along the trajectories."""
    out = dict(values)
    for fluent, path in traj.items():
        out[fluent] = path.at(tau)
    return out
