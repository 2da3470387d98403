"""Constant folding and flattening of ground conditions."""

from __future__ import annotations

from collections.abc import Iterable

from . import ir

_NEGATED = {"<": ">=", "<=": ">", "=": "!=", "!=": "=", ">=": "<", ">": "<="}


def conj(parts: Iterable[ir.Condition]) -> ir.Condition:
    items: list[ir.Condition] = []
    for p in parts:
        if p == ir.FALSE:
            return ir.FALSE
        if isinstance(p, ir.And):
            items.extend(p.items)
        elif p != ir.TRUE and p not in items:
            items.append(p)
    if not items:
        return ir.TRUE
    return items[0] if len(items) == 1 else ir.And(tuple(items))


def disj(parts: Iterable[ir.Condition]) -> ir.Condition:
    items: list[ir.Condition] = []
    for p in parts:
        if p == ir.TRUE:
            return ir.TRUE
        if isinstance(p, ir.Or):
            items.extend(p.items)
        elif p != ir.FALSE and p not in items:
            items.append(p)
    if not items:
        return ir.FALSE
    return items[0] if len(items) == 1 else ir.Or(tuple(items))


def negate(c: ir.Condition) -> ir.Condition:
    """Negation pushed through constants, comparisons and double negation."""
    if isinstance(c, ir.Truth):
        return ir.Truth(not c.value)
    if isinstance(c, ir.Not):
        return c.item
    if isinstance(c, ir.Compare):
        return ir.Compare(_NEGATED[c.op], c.expr)
    return ir.Not(c)
