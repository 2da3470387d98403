"""Timed initial literals (PDDL 2.2) compiled into a clock process and events.

``(at 50 (sunny))`` in ``:init`` makes ``(sunny)`` true at time 50 whatever the plan
does. We add a clock fluent that a process with an empty precondition raises at rate
1 from 0, and one event per distinct time ``t``: its precondition
``clock >= t and not fired_t`` holds first at ``t`` exactly, so it fires then, before
the plan's actions of that instant (flow-triggered events come first), applies every
literal and value timed at ``t`` at once and marks itself fired. This is the
compilation of timed initial literals into PDDL+ of Fox, Long and Halsey (2004).
"""

from __future__ import annotations

from fractions import Fraction

from . import ir
from . import syntax as S
from .ground import Grounder
from .poly import Poly
from .read_common import Context
from .read_constraint import fresh_name as fresh


def compile_timed_facts(
    g: Grounder, problem: S.Problem, ctx: Context
) -> tuple[list[ir.GroundProcess], list[ir.GroundEvent]]:
    """The clock process and one event per time; the clock starts at 0 in ``g.values``."""
    if not problem.timed_facts:
        return [], []
    domain = g.domain
    clock_head = fresh("til-clock", set(domain.functions))
    clock = f"({clock_head})"
    g.dynamic_funcs.add(clock_head)
    g.values[clock] = Fraction(0)
    taken_preds = set(domain.predicates)
    taken_ops = {op.name for op in domain.operators}
    events = []
    for time in sorted({t.time for t in problem.timed_facts}):
        facts = [t for t in problem.timed_facts if t.time == time]
        fired_head = fresh("til-fired", taken_preds)
        taken_preds.add(fired_head)
        g.dynamic_preds.add(fired_head)
        fired = f"({fired_head})"
        name = fresh("til-at", taken_ops)
        taken_ops.add(name)
        effects = g.effects(tuple(t.effect for t in facts), {}, [])
        pre = ir.And((ir.Compare(">=", Poly.var(clock) - time), ir.Not(ir.Atom(fired))))
        events.append(ir.GroundEvent(f"({name})", pre, (*effects, ir.BoolEffect(fired, True))))
        ctx.warn(
            f"{len(facts)} timed initial literal(s) at time {_show(time)} read as event "
            f"({name}) on the clock {clock}",
            facts[0].pos,
        )
    tick = ir.GroundProcess(f"({clock_head}-flow)", ir.TRUE, (ir.RateTerm(clock, Poly.const(1)),))
    return [tick], events


def _show(time: Fraction) -> str:
    return str(float(time)) if Fraction(float(time)) == time else str(time)
