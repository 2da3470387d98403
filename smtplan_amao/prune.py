"""Pass: fold the numeric fluents that can never get a value.

Grounding folds the functions that no operator of the *domain* changes. This pass
works on the ground operators: a numeric fluent without an initial value stays
undefined forever when no ground ``assign`` that can happen gives it one (a least
fixpoint: an ``assign`` counts only if its operator's precondition is not false on
undefined values). A comparison on an undefined value is false, the rule the grounder
applies to undefined static functions (as in PDDL 2.1); operators whose precondition
becomes false are dropped, and so are actions whose effects would read an undefined
value (applying one is an error). Published files rely on this: the AMAO problems give
no angle to the anchor link, whose wraparound events then read a value that never
exists.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from . import ir
from .read_common import Context
from .simplify import cond_names, map_compares

Op = ir.GroundAction | ir.GroundProcess | ir.GroundEvent


def prune(
    ops: list[Op], goal: ir.Condition, init_values: set[str], ctx: Context
) -> tuple[list[Op], ir.Condition, frozenset[str]]:
    """Fold never-defined fluents into ``ops`` and ``goal``; also return those fluents."""
    undefined: frozenset[str] = frozenset()
    while True:
        new = _never_defined(ops, _mentioned_fluents(ops) - init_values)
        if new == undefined:
            return ops, fold(goal, undefined), undefined
        undefined = new
        ops = [op for op in (_simplify(op, undefined, ctx) for op in ops) if op is not None]


def fold(c: ir.Condition, undefined: frozenset[str]) -> ir.Condition:
    """``c`` with every comparison on an undefined fluent replaced by false."""
    return map_compares(c, lambda cmp: ir.FALSE if cmp.expr.variables() & undefined else cmp)


def _never_defined(ops: list[Op], candidates: set[str]) -> frozenset[str]:
    """The least fixpoint: a fluent gets a value only from an op that can happen."""
    undefined = frozenset(candidates)
    while True:
        assigned = {
            e.fluent
            for op in ops
            if fold(op.precondition, undefined) != ir.FALSE
            for e in flat_effects(op.effects)
            if isinstance(e, ir.NumericEffect) and e.op == "assign"
        }
        if not undefined & assigned:
            return undefined
        undefined = undefined - assigned


def _simplify(op: Op, undefined: frozenset[str], ctx: Context) -> Op | None:
    pre = fold(op.precondition, undefined)
    if pre == ir.FALSE:
        return None
    numeric = [e for e in flat_effects(op.effects) if isinstance(e, ir.NumericEffect)]
    reads = {v for e in numeric for v in _read(e)}
    if isinstance(op, ir.GroundAction) and reads & undefined:
        name = sorted(reads & undefined)[0]
        ctx.warn(
            f"action {op.name} dropped: its effect reads {name}, which never has a value", None
        )
        return None
    return replace(op, precondition=pre)


def _read(e: ir.NumericEffect) -> set[str]:
    own = set() if e.op == "assign" else {e.fluent}
    return own | set(e.expr.variables())


def flat_effects(effects: Iterable[ir.Effect]) -> Iterable[ir.BoolEffect | ir.NumericEffect]:
    """The effects, those under conditions included (their conditions not read)."""
    for e in effects:
        if isinstance(e, ir.ConditionalEffect):
            yield from flat_effects(e.effects)
        else:
            yield e


def _mentioned_fluents(ops: list[Op]) -> set[str]:
    fluents: set[str] = set()
    for op in ops:
        fluents |= _condition_fluents(op.precondition)
        for e in flat_effects(op.effects):
            if isinstance(e, ir.NumericEffect):
                fluents |= _read(e) | {e.fluent}
        for r in getattr(op, "rates", ()):
            fluents |= r.rate.variables() | {r.fluent}
    return fluents


def _condition_fluents(c: ir.Condition) -> set[str]:
    return cond_names(c, atoms=False)
