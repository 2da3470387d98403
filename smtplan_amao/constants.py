"""Pass: fold the numeric fluents whose value never changes.

Grounding folds the functions that no effect of the domain writes. Some fluents are
written, but never changed: every ground write that is left assigns the value the
fluent already has (a reset to its initial value), and no rate moves it.
The paper's Modified MCUA files are such a case: the process that accelerates gravity
needs a predicate that nothing makes true, so each ``(speed-g ?l)`` stays at its initial
0 and is only ever reset to 0. Such a fluent is a constant: folding it turns products
of a speed and a duration into linear terms (the solver stays in linear arithmetic),
drops rates that are zero, and decides the comparisons on it. Folding can make more
writes constant, so the pass repeats until nothing changes.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

from . import ir
from .evaluate import compare_holds
from .poly import Poly
from .roots import exact_sign
from .simplify import map_compares

Op = ir.GroundAction | ir.GroundProcess | ir.GroundEvent
Values = dict[str, Poly]


def fold_constants(task: ir.Task) -> ir.Task:
    """``task`` with every fluent that never changes folded into a static value."""
    while True:
        found = _unchanging(task)
        if not found:
            return task
        task = fold_task(task, found)


def _unchanging(task: ir.Task) -> dict[str, Fraction]:
    moved = {r.fluent for p in task.processes for r in p.rates}
    candidates = {f: v for f, v in task.init_values.items() if f not in moved}
    for op in _ops(task):
        for e in _numeric(op.effects):
            if e.fluent in candidates and not _keeps(e, candidates[e.fluent]):
                del candidates[e.fluent]
    return candidates


def _keeps(e: ir.NumericEffect, value: Fraction) -> bool:
    """Whether the write assigns the value the fluent has. Only assignments count: two
    assignments of one value at once are no conflict, so dropping them changes no
    verdict, whereas an assignment beside an ``increase`` by 0 is a conflict."""
    return e.op == "assign" and e.expr.is_constant() and e.expr.constant_value() == value


def _numeric(effects: tuple[ir.Effect, ...]) -> list[ir.NumericEffect]:
    out: list[ir.NumericEffect] = []
    for e in effects:
        if isinstance(e, ir.NumericEffect):
            out.append(e)
        elif isinstance(e, ir.ConditionalEffect):
            out.extend(_numeric(e.effects))
    return out


def fold_task(
    task: ir.Task, found: dict[str, Fraction], atoms: dict[str, bool] | None = None
) -> ir.Task:
    """``task`` with the fluents of ``found`` (and the atoms of ``atoms``) replaced by
    their values: decided conditions folded, operators that cannot run dropped."""
    values = {f: Poly.const(v) for f, v in found.items()}
    atoms = atoms or {}
    ops = [op for op in (_fold_op(op, values, atoms) for op in _ops(task)) if op is not None]
    metric = task.metric
    if metric is not None and metric.expr is not None:
        try:
            metric = replace(metric, expr=_poly(metric.expr, values))
        except ZeroDivisionError:
            pass  # the plan's metric value is undefined either way; the validator says so
    return replace(
        task,
        fluents=tuple(f for f in task.fluents if f not in found),
        init_values={f: v for f, v in task.init_values.items() if f not in found},
        static_values={**task.static_values, **found},
        actions=tuple(o for o in ops if isinstance(o, ir.GroundAction)),
        processes=tuple(o for o in ops if isinstance(o, ir.GroundProcess)),
        events=tuple(o for o in ops if isinstance(o, ir.GroundEvent)),
        goal=fold_condition(task.goal, values, atoms),
        metric=metric,
    )


def _ops(task: ir.Task) -> list[Op]:
    return [*task.actions, *task.processes, *task.events]


def _fold_op(op: Op, values: Values, atoms: dict[str, bool]) -> Op | None:
    pre = fold_condition(op.precondition, values, atoms)
    if pre == ir.FALSE:
        return None  # checked first: a divisor that is 0 makes the guard false
    effects = _fold_effects(op.effects, values, atoms)
    if not isinstance(op, ir.GroundProcess):
        return replace(op, precondition=pre, effects=effects)
    rates = tuple(
        ir.RateTerm(r.fluent, rate, r.pos)
        for r in op.rates
        if (rate := _poly(r.rate, values)) != Poly()
    )
    if not rates and not effects:
        return None  # active or not, it changes nothing
    return replace(op, precondition=pre, rates=rates, effects=effects)


def _fold_effects(
    effects: tuple[ir.Effect, ...], values: Values, atoms: dict[str, bool]
) -> tuple[ir.Effect, ...]:
    out: list[ir.Effect] = []
    for e in effects:
        if isinstance(e, ir.NumericEffect):
            if e.fluent not in values:  # a write to a folded fluent changes nothing
                out.append(replace(e, expr=_poly(e.expr, values)))
        elif isinstance(e, ir.ConditionalEffect):
            cond = fold_condition(e.condition, values, atoms)
            inner = () if cond == ir.FALSE else _fold_effects(e.effects, values, atoms)
            if cond == ir.TRUE:
                out.extend(inner)
            elif inner:
                out.append(ir.ConditionalEffect(cond, inner))
        elif e.atom not in atoms:  # (a folded atom is only ever written its own value)
            out.append(e)
    return tuple(out)


def fold_condition(
    c: ir.Condition, values: Values, atoms: dict[str, bool] | None = None
) -> ir.Condition:
    """``c`` with the fluents of ``values`` (and the atoms of ``atoms``) replaced and
    the decided comparisons folded."""

    def rewrite(cmp: ir.Compare) -> ir.Condition:
        if not cmp.expr.variables() & values.keys():
            return cmp
        try:
            expr = cmp.expr.substitute(values)
        except ZeroDivisionError:
            return ir.FALSE  # a comparison on a quotient by zero is false
        if not expr.is_constant():
            return ir.Compare(cmp.op, expr)
        return ir.Truth(compare_holds(cmp.op, exact_sign(expr.constant_value())))

    if not atoms:
        return map_compares(c, rewrite)
    return map_compares(c, rewrite, lambda a: ir.Truth(atoms[a.name]) if a.name in atoms else a)


def _poly(p: Poly, values: Values) -> Poly:
    return p.substitute(values) if p.variables() & values.keys() else p
