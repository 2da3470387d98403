"""Pass: ground every operator and assemble the ground :class:`ir.Task`."""

from __future__ import annotations

from . import ir
from . import syntax as S
from .errors import InputError, UnsupportedFeature
from .evaluate import compares_in
from .ground import Grounder, UndefinedValue, effects_defined, fluent_head, ground_name
from .prune import prune
from .read_common import Context
from .simplify import conj
from .split_rates import split_process
from .timed_literals import compile_timed_facts


def instantiate(domain: S.Domain, problem: S.Problem, ctx: Context | None = None) -> ir.Task:
    ctx = ctx or Context(("grounding",))
    g = Grounder(domain, problem)
    _warn_conflicting_values(problem, ctx)
    actions, processes, events = [], [], []
    for op in domain.operators:
        for binding in g.bindings(op.params, op.precondition):
            with g.at_instant(op.kind == "action"):  # processes and events are watched
                pre = g.condition(op.precondition, binding)
            if pre == ir.FALSE:
                continue  # static part false: never applicable
            rates: list[ir.RateTerm] = []
            name = ground_name(op.name, tuple(binding[p.name] for p in op.params))
            try:
                with g.at_instant(op.kind != "process"):  # rates flow, effects apply once
                    effects = tuple(g.effects(op.effects, binding, rates))
            except UndefinedValue as exc:
                ctx.warn(
                    f"{op.kind} {name} dropped: its effect reads {exc.args[0]}, which "
                    "has no initial value",
                    op.pos,
                )
                continue
            plain = [r for r in rates if isinstance(r, ir.RateTerm)]
            pre = conj([*effects_defined(list(effects), plain), pre])
            if op.kind != "action":
                _refuse_watched_quotients(pre, g, op)
            if op.kind == "process":
                processes += split_process(name, pre, rates, effects)
            elif op.kind == "event":
                events.append(ir.GroundEvent(name, pre, effects, op.invariant))
            else:
                actions.append(ir.GroundAction(name, pre, effects))
    ticks, timed_events = compile_timed_facts(g, problem, ctx)
    processes += ticks
    events += timed_events
    init_true = {f for f in g.facts if fluent_head(f) in g.dynamic_preds}
    with g.at_instant():  # the goal is asked of the final state only
        goal = g.condition(S.Connective("and", (problem.goal, *domain.goal_extras)), {})
    ops, goal, _ = prune(
        actions + processes + events,
        goal,
        set(g.values),
        ctx,
    )
    actions = [o for o in ops if isinstance(o, ir.GroundAction)]
    processes = [o for o in ops if isinstance(o, ir.GroundProcess)]
    events = [o for o in ops if isinstance(o, ir.GroundEvent)]
    _warn_uninitialised(processes, g, ctx)
    atoms, fluents = _mentioned(actions + processes + events, goal)
    atoms |= init_true
    fluents |= {f for f in g.values if fluent_head(f) in g.dynamic_funcs}
    return ir.Task(
        domain_name=domain.name,
        problem_name=problem.name,
        requirements=tuple(sorted(set(domain.requirements) | set(problem.requirements))),
        atoms=tuple(sorted(atoms)),
        fluents=tuple(sorted(fluents)),
        init_true=frozenset(init_true),
        init_values={
            f: v for f, v in sorted(g.values.items()) if fluent_head(f) in g.dynamic_funcs
        },
        actions=tuple(actions),
        processes=tuple(processes),
        events=tuple(events),
        goal=goal,
        metric=_metric(g, problem),
        static_true=frozenset(f for f in g.facts if fluent_head(f) not in g.dynamic_preds),
        static_values={f: v for f, v in g.values.items() if fluent_head(f) not in g.dynamic_funcs},
    )


def _refuse_watched_quotients(pre: ir.Condition, g: Grounder, op: S.Operator) -> None:
    """A process's or event's precondition is watched over intervals, so it must stay
    polynomial in time: an effect's divisor that itself divides by a changing fluent
    leaves a quotient in the guard that the divisor is not zero."""
    for cmp in compares_in(pre):
        for quotient in sorted(cmp.expr.reciprocals()):
            den = quotient.den
            moving = sorted(f for f in den.variables() if fluent_head(f) in g.continuous_funcs)
            if moving:
                raise UnsupportedFeature(
                    "unsupported PDDL+ feature: division by a fluent that changes "
                    f"continuously in the guard of a divisor of {op.kind} {op.name}",
                    op.pos,
                    found=f"(/ ... {den}) with {moving[0]} changed by a continuous effect",
                )


def _warn_conflicting_values(problem: S.Problem, ctx: Context) -> None:
    """A fluent given two different initial values: the later one stands (as read)."""
    first: dict[str, S.InitValue] = {}
    for item in problem.init_values:
        name = ground_name(item.fluent.name, item.fluent.args)
        seen = first.setdefault(name, item)
        if seen.value != item.value:
            where = f"{seen.fluent.pos.line}:{seen.fluent.pos.col}"
            ctx.warn(
                f"{name} has two initial values ({seen.value} at {where}, then "
                f"{item.value}): the later one is used",
                item.fluent.pos,
            )


def _warn_uninitialised(processes: list, g: Grounder, ctx: Context) -> None:
    """A fluent that flows but never gets a value is undefined: say so."""
    flowing = sorted({r.fluent for p in processes for r in p.rates} - set(g.values))
    for fluent in flowing:
        ctx.warn(
            f"numeric fluent {fluent} is changed by a process but has no initial "
            "value: it is undefined until an effect assigns it",
            None,
        )


def _metric(g: Grounder, problem: S.Problem) -> ir.Metric | None:
    if problem.metric is None:
        return None
    direction, expr, text = problem.metric
    if expr is None:
        return ir.Metric(direction, None, text)
    try:
        return ir.Metric(direction, g.defined(expr, {}), text)
    except UndefinedValue as exc:
        raise InputError(
            f"the metric reads {exc.args[0]}, which has no initial value",
            getattr(expr, "pos", None),
            ("problem", "metric"),
            expected="a function given a value in :init or changed by the plan",
        ) from None


def _mentioned(ops, goal: ir.Condition) -> tuple[set[str], set[str]]:
    atoms: set[str] = set()
    fluents: set[str] = set()

    def cond(c: ir.Condition) -> None:
        if isinstance(c, ir.Atom):
            atoms.add(c.name)
        elif isinstance(c, ir.Compare):
            fluents.update(c.expr.variables())
        elif isinstance(c, ir.Not):
            cond(c.item)
        elif isinstance(c, (ir.And, ir.Or)):
            for item in c.items:
                cond(item)

    def effect(e: ir.Effect) -> None:
        if isinstance(e, ir.BoolEffect):
            atoms.add(e.atom)
        elif isinstance(e, ir.NumericEffect):
            fluents.add(e.fluent)
            fluents.update(e.expr.variables())
        else:
            cond(e.condition)
            for inner in e.effects:
                effect(inner)

    for op in ops:
        cond(op.precondition)
        for e in op.effects:
            effect(e)
        for r in getattr(op, "rates", ()):
            fluents.add(r.fluent)
            fluents.update(r.rate.variables())
    cond(goal)
    return atoms, fluents
