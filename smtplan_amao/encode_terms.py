"""Solver terms for polynomials, conditions and effects over one symbolic state.

A :class:`SymState` maps every atom and fluent to a back-end term. Conditions are read
in two ways, as the validator reads them (:mod:`smtplan_amao.validate`):

* ``exact``: each comparison ``p OP 0`` with the value of ``p`` now;
* ``right``: the truth on ``(t, t + eps)`` under the flow of the interval that starts
  here: a comparison whose value is zero takes the sign of its first non-zero time
  derivative (Lie derivatives along the vector field, with the interval's activities).

An event is enabled when its precondition holds ``exact`` or ``right``; a process is
active on an interval when its precondition holds ``right`` at the interval's start.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any

from . import ir
from .backend_registry import Backend
from .encode_flows import ACT, TAU, lie_derivative
from .identity import by_identity
from .poly import Poly, Reciprocal

Term = Any


def smt_name(*parts: object) -> str:
    """A simple SMT-LIB symbol: ``h3.c0.1.angle_l1_v``."""
    return ".".join(re.sub(r"[^A-Za-z0-9_\-]+", "_", str(p)).strip("_") for p in parts)


@dataclass
class SymState:
    values: dict[str, Term]
    memo: dict[Any, Term] = field(default_factory=dict)

    def derive(self, changed: dict[str, Term]) -> SymState:
        return SymState({**self.values, **changed})


_SERIAL = itertools.count(1)


@dataclass
class Motion:
    """The flow used for right limits: the vector field and the activity terms."""

    field: dict[str, Poly]
    acts: dict[str, Term]  # act symbol -> Boolean term
    derivatives: dict[Poly, list[Poly]]
    depth: int
    serial: int = field(default_factory=lambda: next(_SERIAL))  # a memo key, never reused
    drop: str | None = None  # an act symbol read as false (the motion of the others)

    def without(self, sym: str) -> Motion:
        """The same motion with process ``sym`` switched off; it shares the memoised
        terms of this motion instead of building its own (most of the encoding time)."""
        return Motion(self.field, self.acts, self.derivatives, self.depth, self.serial, sym)

    def chain(self, poly: Poly) -> list[Poly]:
        """``[D(p), D^2(p), ...]`` up to the first zero (at most ``depth`` long)."""
        if poly not in self.derivatives:
            out: list[Poly] = []
            cur = poly
            for _ in range(self.depth):
                cur = lie_derivative(cur, self.field)
                if not cur.terms:
                    break
                out.append(cur)
            self.derivatives[poly] = out
        return self.derivatives[poly]


def poly_term(b: Backend, poly: Poly, lookup: Callable[[str], Term], acts: dict[str, Term]) -> Term:
    """Sum of monomials; monomials with activity symbols are grouped under one ite."""
    parts = [term for _, term in poly_groups(b, poly, lookup, acts)]
    return b.add(parts) if parts else b.num(0)


def poly_groups(
    b: Backend, poly: Poly, lookup: Callable[[str], Term], acts: dict[str, Term]
) -> list[tuple[tuple[str, ...], Term]]:
    """The monomials of ``poly`` grouped by their activity symbols: (guard, guarded sum)."""
    groups: dict[tuple[str, ...], list[Term]] = {}
    for guard, coeff, rest in _shape(poly):
        factors = [] if coeff == 1 else [b.num(coeff)]
        for var, exp in rest:
            if isinstance(var, Reciprocal):  # 1/d: SMT division (nonlinear unless d is fixed)
                inverse = b.div(b.num(1), poly_term(b, var.den, lookup, acts))
                factors.extend([inverse] * exp)
            else:
                factors.extend([lookup(var)] * exp)
        groups.setdefault(guard, []).append(b.mul(factors) if factors else b.num(1))
    parts = []
    for guard, items in groups.items():
        total = b.add(items)
        parts.append(
            (
                guard,
                total if not guard else b.ite(b.and_([acts[g] for g in guard]), total, b.num(0)),
            )
        )
    return parts


@by_identity()  # (the rate sums of a motion are read at every state of every bound)
def _shape(poly: Poly) -> tuple[tuple[tuple[str, ...], Fraction, tuple[tuple[str, int], ...]], ...]:
    """Each monomial as (its activity symbols, its coefficient, its other factors)."""
    return tuple(
        (
            tuple(v for v, _ in mono if v.startswith(ACT)),
            coeff,
            tuple((v, e) for v, e in mono if not v.startswith(ACT)),
        )
        for mono, coeff in poly.terms.items()
    )


class Conditions:
    """Condition and effect terms over symbolic states for one task and back end."""

    def __init__(self, b: Backend, static: dict[str, Fraction]) -> None:
        self.b = b
        self.static = static
        self.memo: dict[tuple[Any, ...], Term] = {}
        self.vars: dict[int, tuple[str, ...]] = {}

    def _key(self, kind: str, cond: ir.Condition, state: SymState, motion: Motion | None) -> Any:
        """Memo key: the condition, the motion and the terms of what it reads."""
        names = self.vars.get(id(cond))
        if names is None:
            names = tuple(sorted(_read_names(cond, motion.field if motion else {})))
            self.vars[id(cond)] = names
        terms = tuple(id(state.values.get(n)) for n in names)
        return (kind, id(cond), (motion.serial, motion.drop) if motion else 0, terms)

    def lookup(self, state: SymState, tau: Term | None = None) -> Callable[[str], Term]:
        def get(name: str) -> Term:
            if name == TAU:
                return tau
            if name in state.values:
                return state.values[name]
            if name in self.static:
                return self.b.num(self.static[name])
            raise KeyError(name)

        return get

    def value(self, poly: Poly, state: SymState, motion: Motion | None = None) -> Term:
        drop = motion.drop if motion else None
        key = (poly, motion.serial if motion else 0, drop)
        if key not in state.memo:
            groups = self._groups(poly, state, motion)
            if drop is None:
                parts = [term for _, term in groups]
                state.memo[key] = self.b.add(parts) if parts else self.b.num(0)
            else:  # the motion of the others: the whole sum less the dropped process's
                # terms (one short sum per process instead of all the others' terms again)
                whole = self.value(poly, state, replace(motion, drop=None))
                minus = [self.b.mul([self.b.num(-1), t]) for g, t in groups if drop in g]
                state.memo[key] = self.b.add([whole, *minus]) if minus else whole
        return state.memo[key]

    def _groups(
        self, poly: Poly, state: SymState, motion: Motion | None
    ) -> list[tuple[tuple[str, ...], Term]]:
        key = ("groups", poly, motion.serial if motion else 0)
        if key not in state.memo:
            acts = motion.acts if motion else {}
            state.memo[key] = poly_groups(self.b, poly, self.lookup(state), acts)
        return state.memo[key]

    def compare(self, c: ir.Compare, state: SymState, motion: Motion | None) -> Term:
        # one comparison is read by many preconditions (a link's angle against a
        # threshold, by every process of that link): its term is built once per state
        key = ("cmp", c.op, c.expr, (motion.serial, motion.drop) if motion else 0)
        found = state.memo.get(key)
        if found is None:
            found = state.memo[key] = self._compare(c, state, motion)
        return found

    def _compare(self, c: ir.Compare, state: SymState, motion: Motion | None) -> Term:
        b = self.b
        zero = b.num(0)
        if motion is None:
            return b.cmp(c.op, self.value(c.expr, state), zero)
        # only the signs the operator needs, each once per expression and motion
        # (``> 0`` and ``<= 0`` of one expression share the positive one)
        if c.op in (">", "<="):
            pos = self._first_sign(c.expr, state, motion, ">")
            return pos if c.op == ">" else b.not_(pos)
        neg = self._first_sign(c.expr, state, motion, "<")
        if c.op in ("<", ">="):
            return neg if c.op == "<" else b.not_(neg)
        pos = self._first_sign(c.expr, state, motion, ">")
        if c.op == "=":
            return b.and_([b.not_(pos), b.not_(neg)])
        return b.or_([pos, neg])

    def _first_sign(self, expr: Poly, state: SymState, motion: Motion, op: str) -> Term:
        """``expr`` is ``op`` 0 just after now: the first of its value and its
        derivatives along ``motion`` that is not zero has that sign."""
        key = ("sign", op, expr, motion.serial, motion.drop)
        found = state.memo.get(key)
        if found is not None:
            return found
        b = self.b
        zero = b.num(0)
        seq = [self.value(expr, state)] + [self.value(d, state, motion) for d in motion.chain(expr)]
        options = []
        for k, term in enumerate(seq):
            zeros = [b.cmp("=", s, zero) for s in seq[:k]]
            options.append(b.and_([*zeros, b.cmp(op, term, zero)]))
        found = state.memo[key] = b.or_(options)
        return found

    def holds(self, cond: ir.Condition, state: SymState, motion: Motion | None = None) -> Term:
        """``motion=None``: exact; else the right limit under ``motion``."""
        b = self.b
        if isinstance(cond, ir.Truth):
            return b.true if cond.value else b.false
        if isinstance(cond, ir.Atom):
            return state.values.get(cond.name, b.false)
        if isinstance(cond, ir.Compare):
            return self.compare(cond, state, motion)
        if isinstance(cond, ir.Not):
            return b.not_(self.holds(cond.item, state, motion))
        items = [self.holds(c, state, motion) for c in cond.items]
        return b.and_(items) if isinstance(cond, ir.And) else b.or_(items)

    def enabled(self, cond: ir.Condition, state: SymState, motion: Motion | None) -> Term:
        """An event's precondition: exactly now, or just after now (memoised)."""
        key = self._key("enabled", cond, state, motion)
        if key not in self.memo:
            exact = self.holds(cond, state)
            right = None if motion is None else self.holds(cond, state, motion)
            term = exact if right is None else self.b.or_([exact, right])
            # the key holds ids of terms: keep them alive so that no id is ever reused
            alive = tuple(state.values.get(n) for n in self.vars[id(cond)])
            self.memo[key] = (term, alive, cond)
        return self.memo[key][0]


def _read_names(cond: ir.Condition, field: dict[str, Poly]) -> set[str]:
    """Atoms and fluents a condition reads, with the fluents its motion reads."""
    from .encode_cone import cond_vars

    names = cond_vars(cond)
    for f in list(names):
        if f in field:
            names |= {v for v in field[f].variables() if not v.startswith(ACT)}
    return names
