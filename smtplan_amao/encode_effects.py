"""Guarded effects: the next symbolic state after some operators fire together.

Each operator contributes its effects under a guard term (it fires / is chosen). As in
the validator (:func:`smtplan_amao.evaluate.apply_effects`): expressions and ``when``
conditions are read in the state before; deletes apply before adds; increases and
decreases on one fluent add up; an assign (or scale) together with any other write of
the same fluent is a conflict, so two such guards are made mutually exclusive.
Only written variables get a fresh solver variable; the rest reuse the old term.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any

from . import ir
from .encode_terms import Conditions, SymState

Term = Any
Guarded = tuple[Term, tuple[ir.Effect, ...]]


def _flatten(
    conds: Conditions, guard: Term, effects: tuple[ir.Effect, ...], state: SymState
) -> list[tuple[Term, ir.BoolEffect | ir.NumericEffect]]:
    out: list[tuple[Term, ir.BoolEffect | ir.NumericEffect]] = []
    for eff in effects:
        if isinstance(eff, ir.ConditionalEffect):
            inner = conds.b.and_([guard, conds.holds(eff.condition, state)])
            out.extend(_flatten(conds, inner, eff.effects, state))
        else:
            out.append((guard, eff))
    return out


def apply_guarded(
    conds: Conditions,
    guarded: list[Guarded],
    state: SymState,
    fresh: Callable[[str, Term], Term],
    side: list[Term],
) -> SymState:
    """The state after the guarded effects; ``fresh(name, expr)`` makes a defined variable.

    Mutual-exclusion constraints for conflicting writes are appended to ``side``.
    """
    flat = [x for g, effs in guarded for x in _flatten(conds, g, effs, state)]
    changed: dict[str, Term] = {}
    for atom, items in _group(flat, ir.BoolEffect).items():
        changed[atom] = fresh(atom, _bool_update(conds, items, state.values[atom]))
    for fluent, items in _group(flat, ir.NumericEffect).items():
        expr = _numeric_update(conds, items, state, side)
        changed[fluent] = fresh(fluent, expr)
    return state.derive(changed) if changed else state


def _group(flat: list[tuple[Term, Any]], kind: type) -> dict[str, list[tuple[Term, Any]]]:
    groups: dict[str, list[tuple[Term, Any]]] = {}
    for guard, eff in flat:
        if isinstance(eff, kind):
            key = eff.atom if isinstance(eff, ir.BoolEffect) else eff.fluent
            groups.setdefault(key, []).append((guard, eff))
    return dict(sorted(groups.items()))


def _bool_update(conds: Conditions, items: list[tuple[Term, ir.BoolEffect]], old: Term) -> Term:
    b = conds.b
    adds = [g for g, e in items if e.value]
    dels = [g for g, e in items if not e.value]
    kept = b.and_([old, b.not_(b.or_(dels))]) if dels else old
    return b.or_([*adds, kept]) if adds else kept


def _numeric_update(
    conds: Conditions,
    items: list[tuple[Term, ir.NumericEffect]],
    state: SymState,
    side: list[Term],
) -> Term:
    b = conds.b
    fluent = items[0][1].fluent
    old = state.values[fluent]
    excl = {i for i, (_, e) in enumerate(items) if e.op not in ("increase", "decrease")}
    for i in range(len(items)):
        for j in range(i + 1, len(items)):
            if i in excl or j in excl:
                side.append(b.not_(b.and_([items[i][0], items[j][0]])))
    deltas = []
    for g, e in items:
        if e.op in ("increase", "decrease"):
            rhs = conds.value(e.expr, state)
            delta = rhs if e.op == "increase" else b.mul([b.num(-1), rhs])
            deltas.append(b.ite(g, delta, b.num(0)))
    result = b.add([old, *deltas]) if deltas else old
    for i in sorted(excl, reverse=True):
        g, e = items[i]
        result = b.ite(g, _exclusive_value(conds, e, old, state), result)
    return result


def _exclusive_value(conds: Conditions, eff: ir.NumericEffect, old: Term, state: SymState) -> Term:
    b = conds.b
    rhs = conds.value(eff.expr, state)
    if eff.op == "assign":
        return rhs
    if eff.op == "scale-up":
        return b.mul([old, rhs])
    if eff.expr.is_constant() and eff.expr.constant_value() != 0:
        return b.mul([old, b.num(Fraction(1) / eff.expr.constant_value())])
    return b.div(old, rhs)
