"""Cone of influence: keep only the atoms, fluents and operators that can matter to the goal.

A variable is relevant when the goal reads it, or when an operator that writes a
relevant variable reads it (in its precondition, an effect's expression or condition,
or a rate). Operators that write no relevant variable are dropped, and effects on
irrelevant variables are stripped. The validator still simulates the whole task; the
dropped parts cannot change anything the kept parts read.
"""

from __future__ import annotations

from dataclasses import replace

from . import ir
from .identity import by_identity
from .simplify import cond_names

Operator = ir.GroundAction | ir.GroundEvent | ir.GroundProcess


def cond_vars(cond: ir.Condition) -> frozenset[str]:
    """Atoms and fluents a condition reads."""
    return cond_names(cond)


@by_identity()  # an operator's effects are shared by every search's copy of the task
def effect_writes(effects: tuple[ir.Effect, ...]) -> frozenset[str]:
    out: set[str] = set()
    for eff in effects:
        if isinstance(eff, ir.BoolEffect):
            out.add(eff.atom)
        elif isinstance(eff, ir.NumericEffect):
            out.add(eff.fluent)
        else:
            out |= effect_writes(eff.effects)
    return frozenset(out)


def effect_reads(effects: tuple[ir.Effect, ...]) -> set[str]:
    out: set[str] = set()
    for eff in effects:
        if isinstance(eff, ir.NumericEffect):
            out |= set(eff.expr.variables())
            if eff.op != "assign":
                out.add(eff.fluent)
        elif isinstance(eff, ir.ConditionalEffect):
            out |= cond_vars(eff.condition) | effect_reads(eff.effects)
    return out


@by_identity()
def writes(op: Operator) -> frozenset[str]:
    out = effect_writes(op.effects)
    if isinstance(op, ir.GroundProcess):
        out |= {r.fluent for r in op.rates}
    return out


@by_identity()
def reads(op: Operator) -> frozenset[str]:
    out = cond_vars(op.precondition) | effect_reads(op.effects)
    if isinstance(op, ir.GroundProcess):
        out |= {v for r in op.rates for v in r.rate.variables()}
    return out


def relevant_vars(task: ir.Task, also: frozenset[str] = frozenset()) -> set[str]:
    """What the goal reads, closed under "an operator that writes a kept variable reads
    these"; also every atom that both an event and a process's Boolean effect write: the
    validator simulates the whole task, and such a pair can livelock (a flag that a
    process sets again after an event cleared it) even where nothing reaches the goal."""
    ops: list[Operator] = [*task.actions, *task.events, *task.processes]
    relevant = cond_vars(task.goal) | _fought_over(task) | set(also)
    changed = True
    while changed:
        changed = False
        for op in ops:
            if writes(op) & relevant and not reads(op) <= relevant:
                relevant |= reads(op)
                changed = True
    return relevant


def _fought_over(task: ir.Task) -> set[str]:
    by_events = set().union(*(effect_writes(e.effects) for e in task.events))
    by_processes = set().union(*(effect_writes(p.effects) for p in task.processes))
    return by_events & by_processes


def _strip(effects: tuple[ir.Effect, ...], keep: set[str]) -> tuple[ir.Effect, ...]:
    out: list[ir.Effect] = []
    for eff in effects:
        if isinstance(eff, ir.ConditionalEffect):
            inner = _strip(eff.effects, keep)
            if inner:
                out.append(replace(eff, effects=inner))
        elif (eff.atom if isinstance(eff, ir.BoolEffect) else eff.fluent) in keep:
            out.append(eff)
    return tuple(out)


def cone_of_influence(task: ir.Task, also: frozenset[str] = frozenset()) -> ir.Task:
    """The task restricted to what can matter to the goal (and to the fluents ``also``,
    e.g. those of a metric to optimise)."""
    keep = relevant_vars(task, also)
    actions = tuple(_kept(a, keep) for a in task.actions if writes(a) & keep)
    events = tuple(  # an event reading only kept variables may still livelock: keep it
        _kept(e, keep) for e in task.events if writes(e) & keep or cond_vars(e.precondition) <= keep
    )
    processes = tuple(_kept(p, keep) for p in task.processes if writes(p) & keep)
    return replace(
        task,
        atoms=tuple(a for a in task.atoms if a in keep),
        fluents=tuple(f for f in task.fluents if f in keep),
        actions=actions,
        events=events,
        processes=processes,
    )


def _kept(op: Operator, keep: set[str]) -> Operator:
    """``op`` without its effects (and rates) on variables outside ``keep``: the same
    object when it has none (what is memoised on it serves every cone that keeps it)."""
    if writes(op) <= keep:
        return op
    if isinstance(op, ir.GroundProcess):
        rates = tuple(r for r in op.rates if r.fluent in keep)
        return replace(op, rates=rates, effects=_strip(op.effects, keep))
    return replace(op, effects=_strip(op.effects, keep))
