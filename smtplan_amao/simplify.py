"""Constant folding and flattening of ground conditions."""

from __future__ import annotations

from collections.abc import Callable, Iterable

from . import ir
from .identity import by_identity
from .poly import Poly

_NEGATED = {"<": ">=", "<=": ">", "=": "!=", "!=": "=", ">=": "<", ">": "<="}


def conj(parts: Iterable[ir.Condition]) -> ir.Condition:
    return _junction(parts, ir.And, absorbing=ir.FALSE)


def disj(parts: Iterable[ir.Condition]) -> ir.Condition:
    return _junction(parts, ir.Or, absorbing=ir.TRUE)


def _junction(parts: Iterable[ir.Condition], kind: type, absorbing: ir.Truth) -> ir.Condition:
    """Flatten nested ``kind``, drop the neutral constant, stop at the absorbing one."""
    neutral = ir.Truth(not absorbing.value)
    items: list[ir.Condition] = []
    for p in parts:
        if p == absorbing:
            return absorbing
        if isinstance(p, kind):
            items.extend(i for i in p.items if i not in items)
        elif p != neutral and p not in items:
            items.append(p)
    if not items:
        return neutral
    return items[0] if len(items) == 1 else kind(tuple(items))


def conjuncts(cond: ir.Condition) -> tuple[ir.Condition, ...]:
    """The top-level conjuncts of ``cond`` (``cond`` itself unless it is an ``And``)."""
    return cond.items if isinstance(cond, ir.And) else (cond,)


def negate(c: ir.Condition) -> ir.Condition:
    """Negation pushed through constants, comparisons and double negation."""
    if isinstance(c, ir.Truth):
        return ir.Truth(not c.value)
    if isinstance(c, ir.Not):
        return c.item
    if isinstance(c, ir.Compare):
        return ir.Compare(_NEGATED[c.op], c.expr)
    return ir.Not(c)


def cond_names(cond: ir.Condition, atoms: bool = True) -> frozenset[str]:
    """The fluents a condition compares (and, with ``atoms``, the atoms it reads)."""
    return _names_read(cond) if atoms else _fluents_read(cond)


@by_identity()  # asked of the same preconditions by every search's cone and encoder
def _names_read(cond: ir.Condition) -> frozenset[str]:
    return frozenset(_walk_names(cond, True))


@by_identity()
def _fluents_read(cond: ir.Condition) -> frozenset[str]:
    return frozenset(_walk_names(cond, False))


def _walk_names(cond: ir.Condition, atoms: bool) -> set[str]:
    if isinstance(cond, ir.Atom):
        return {cond.name} if atoms else set()
    if isinstance(cond, ir.Compare):
        return set(cond.expr.variables())
    if isinstance(cond, ir.Not):
        return _walk_names(cond.item, atoms)
    if isinstance(cond, (ir.And, ir.Or)):
        return set().union(*(_walk_names(c, atoms) for c in cond.items))
    return set()


def divisors_defined(exprs: Iterable[Poly]) -> list[ir.Condition]:
    """``d != 0`` for every divisor ``d`` of ``exprs``, inner divisors first.

    A quotient by zero has no value, and a condition reading a value that does not
    exist is false (as for an undefined fluent): these guards come first in the
    conjunction so that an evaluator never divides by zero."""
    out: list[ir.Condition] = []
    for expr in exprs:
        for atom in sorted(expr.reciprocals()):
            for guard in [*divisors_defined([atom.den]), ir.Compare("!=", atom.den)]:
                if guard not in out:
                    out.append(guard)
    return out


def map_compares(
    c: ir.Condition,
    rewrite: Callable[[ir.Compare], ir.Condition],
    atom: Callable[[ir.Atom], ir.Condition] | None = None,
) -> ir.Condition:
    """``c`` with every comparison rewritten (and every atom, by ``atom``), the
    connectives simplified again."""
    if isinstance(c, ir.Compare):
        return rewrite(c)
    if isinstance(c, ir.Atom):
        return c if atom is None else atom(c)
    if isinstance(c, ir.Not):
        return negate(map_compares(c.item, rewrite, atom))
    if isinstance(c, ir.And):
        return conj(map_compares(i, rewrite, atom) for i in c.items)
    if isinstance(c, ir.Or):
        return disj(map_compares(i, rewrite, atom) for i in c.items)
    return c
