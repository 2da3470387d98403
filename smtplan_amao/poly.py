"""Exact multivariate polynomials with Fraction coefficients.

Variables are ground fluent names (strings such as ``"(angle l1 v)"``) or a
:class:`Reciprocal`, the atom ``1/d`` of a non-constant divisor ``d``: a quotient
``a / d`` is ``a * (1/d)``, so sums and products stay polynomial in these atoms.
A monomial is a sorted tuple of ``(variable, exponent)`` pairs; the empty tuple is the
constant monomial. Instances are immutable and hashable, so they can key caches.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from fractions import Fraction
from typing import Any

Monomial = tuple[tuple[str, int], ...]


def _mul_monomials(a: Monomial, b: Monomial) -> Monomial:
    powers: dict[str, int] = dict(a)
    for var, exp in b:
        powers[var] = powers.get(var, 0) + exp
    return tuple(sorted(powers.items()))


class Reciprocal(str):
    """The atom ``1/den`` of a non-constant polynomial ``den``, a variable of its own.

    A str so that monomials stay sorted tuples of names; its text ``1/(den)`` is
    canonical because ``den`` is (equal texts mean equal divisors)."""

    den: Poly

    def __new__(cls, den: Poly) -> Reciprocal:
        atom = super().__new__(cls, f"1/({den})")
        atom.den = den
        return atom

    def __reduce__(self) -> tuple[type, tuple[Poly]]:
        return (Reciprocal, (self.den,))


def fluents_of(var: str) -> frozenset[str]:
    """The fluents a variable reads: itself, or those of a reciprocal's divisor."""
    return var.den.variables() if isinstance(var, Reciprocal) else frozenset((var,))


def _invert(value: Any) -> Any:
    if value == 0:
        raise ZeroDivisionError("division by zero")
    return 1 / value


LinearForm = tuple[Fraction, tuple[tuple[str, Fraction], ...]]


def _linear_form(terms: Mapping[Monomial, Fraction]) -> LinearForm | None:
    const, pairs = Fraction(0), []
    for mono, c in terms.items():
        if not mono:
            const = c
        elif len(mono) == 1 and mono[0][1] == 1 and type(mono[0][0]) is str:  # not 1/d
            pairs.append((mono[0][0], c))
        else:
            return None
    return const, tuple(pairs)


class Poly:
    """A polynomial ``sum(coefficient * monomial)`` kept in canonical form."""

    __slots__ = ("terms", "_key", "_hash", "_variables", "_linear")

    def __init__(self, terms: Mapping[Monomial, Fraction] | None = None) -> None:
        clean = {m: Fraction(c) for m, c in (terms or {}).items() if c != 0}
        self.terms: dict[Monomial, Fraction] = dict(sorted(clean.items()))
        # compared as strings and ints (C speed): equal polynomials are built apart all
        # the time (one per ground precondition) and meet in the memo tables
        self._key = tuple((m, c.numerator, c.denominator) for m, c in self.terms.items())
        self._hash = hash(self._key)
        self._variables: frozenset[str] | None = None
        self._linear: LinearForm | None | bool = False  # (not computed yet)

    # -- construction -------------------------------------------------------
    @staticmethod
    def const(value: Fraction | int) -> Poly:
        return Poly({(): Fraction(value)})

    @staticmethod
    def var(name: str) -> Poly:
        return Poly({((name, 1),): Fraction(1)})

    # -- arithmetic ---------------------------------------------------------
    def __add__(self, other: Poly | Fraction | int) -> Poly:
        other = _lift(other)
        terms = dict(self.terms)
        for m, c in other.terms.items():
            terms[m] = terms.get(m, Fraction(0)) + c
        return Poly(terms)

    __radd__ = __add__

    def __neg__(self) -> Poly:
        return Poly({m: -c for m, c in self.terms.items()})

    def __sub__(self, other: Poly | Fraction | int) -> Poly:
        return self + (-_lift(other))

    def __rsub__(self, other: Poly | Fraction | int) -> Poly:
        return _lift(other) - self

    def __mul__(self, other: Poly | Fraction | int) -> Poly:
        other = _lift(other)
        terms: dict[Monomial, Fraction] = {}
        for m1, c1 in self.terms.items():
            for m2, c2 in other.terms.items():
                m = _mul_monomials(m1, m2)
                terms[m] = terms.get(m, Fraction(0)) + c1 * c2
        return Poly(terms)

    __rmul__ = __mul__

    def __pow__(self, exponent: int) -> Poly:
        result = Poly.const(1)
        for _ in range(exponent):
            result = result * self
        return result

    def divide_by_constant(self, value: Fraction) -> Poly:
        return Poly({m: c / value for m, c in self.terms.items()})

    @staticmethod
    def reciprocal(den: Poly) -> Poly:
        """``1/den`` for a non-constant ``den``, as ``(1/c) * Reciprocal(den/c)`` with
        ``c`` the first coefficient, so that ``1/(2x)`` and ``1/x`` share one atom."""
        lead = next(iter(den.terms.values()))
        return Poly({((Reciprocal(den.divide_by_constant(lead)), 1),): 1 / lead})

    def reciprocals(self) -> frozenset[Reciprocal]:
        return frozenset(v for m in self.terms for v, _ in m if isinstance(v, Reciprocal))

    # -- inspection ---------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if isinstance(other, (int, Fraction)):
            other = Poly.const(other)
        if not isinstance(other, Poly):
            return False
        return self._hash == other._hash and self._key == other._key

    def __hash__(self) -> int:
        return self._hash

    def is_constant(self) -> bool:
        return all(m == () for m in self.terms)

    def constant_value(self) -> Fraction:
        """The constant term (the value when ``is_constant()``)."""
        return self.terms.get((), Fraction(0))

    def variables(self) -> frozenset[str]:
        """The fluents read (through a reciprocal, those of its divisor)."""
        if self._variables is None:  # a Poly is never changed: computed once
            self._variables = frozenset(f for m in self.terms for v, _ in m for f in fluents_of(v))
        return self._variables

    def degree(self) -> int:
        """Total degree; a reciprocal counts as nonlinear (degree 2) in its divisor."""
        return max(
            (sum(e * (2 if isinstance(v, Reciprocal) else 1) for v, e in m) for m in self.terms),
            default=0,
        )

    def is_linear(self) -> bool:
        return self.degree() <= 1

    def linear_coefficients(self) -> dict[str, Fraction]:
        """Coefficients of the degree-1 monomials (only meaningful when linear)."""
        return {m[0][0]: c for m, c in self.terms.items() if len(m) == 1 and m[0][1] == 1}

    def linear_form(self) -> LinearForm | None:
        """``(b, ((x, a), ...))`` when the polynomial is ``b + sum a * x`` over fluents
        (no reciprocal), else None; computed once (thresholds are read at every step)."""
        if self._linear is False:
            self._linear = _linear_form(self.terms)
        return self._linear  # type: ignore[return-value]

    # -- evaluation ---------------------------------------------------------
    def evaluate(self, values: Mapping[str, Any] | Callable[[str], Any]) -> Any:
        """Value under an assignment; works for Fraction and any numeric ring."""
        lookup = values if callable(values) else values.__getitem__
        form = self.linear_form()
        if form is not None:  # the common case: no powers, and a unit factor not applied
            const, pairs = form
            total: Any = const
            for var, a in pairs:
                total = total + lookup(var) if a == 1 else total + a * lookup(var)
            return total
        total = Fraction(0)
        for m, c in self.terms.items():
            term: Any = c
            for var, exp in m:
                x = (
                    _invert(var.den.evaluate(lookup))
                    if isinstance(var, Reciprocal)
                    else lookup(var)
                )
                term = term * (x if exp == 1 else x**exp)  # (most are linear: no power)
            total = total + term
        return total

    def substitute(self, mapping: Mapping[str, Poly]) -> Poly:
        """Replace variables by polynomials (variables absent from the map stay)."""
        result = Poly()
        for m, c in self.terms.items():
            term = Poly.const(c)
            for var, exp in m:
                term = term * _substituted(var, mapping) ** exp
            result = result + term
        return result

    def derivative(self, var: str) -> Poly:
        """``d/dvar``; a divisor that depends on ``var`` is refused by the front end."""
        if any(var in r.den.variables() for r in self.reciprocals()):
            raise ValueError(f"derivative by {var} of a quotient that depends on it")
        terms: dict[Monomial, Fraction] = {}
        for m, c in self.terms.items():
            powers = dict(m)
            if var not in powers:
                continue
            exp = powers[var]
            if exp == 1:
                del powers[var]
            else:
                powers[var] = exp - 1
            key = tuple(sorted(powers.items()))
            terms[key] = terms.get(key, Fraction(0)) + c * exp
        return Poly(terms)

    def __repr__(self) -> str:
        return f"Poly({self})"

    def __str__(self) -> str:
        if not self.terms:
            return "0"
        parts = []
        for m, c in self.terms.items():
            factors = [v if e == 1 else f"{v}^{e}" for v, e in m]
            if not factors:
                parts.append(str(c))
            elif c == 1:
                parts.append("*".join(factors))
            else:
                parts.append("*".join([str(c), *factors]))
        return " + ".join(parts)


def _substituted(var: str, mapping: Mapping[str, Poly]) -> Poly:
    if var in mapping:
        return mapping[var]
    if isinstance(var, Reciprocal):
        den = var.den.substitute(mapping)
        if den.is_constant():
            return Poly.const(_invert(den.constant_value()))
        return Poly.reciprocal(den)
    return Poly.var(var)


def _lift(value: Poly | Fraction | int) -> Poly:
    return value if isinstance(value, Poly) else Poly.const(value)


def poly_sum(items: Iterable[Poly]) -> Poly:
    total = Poly()
    for item in items:
        total = total + item
    return total
