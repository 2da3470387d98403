"""One object per value for the ground task's polynomials and comparisons.

Grounding builds each precondition apart, so the comparison of a link's angle with 180
is a new polynomial in each of the dozens of processes of that link (a thousand at 32
links). The simulator's and the encoder's memos are keyed by those polynomials: equal
keys that are distinct objects are compared term by term at every lookup, the same
object at once. The structure of every condition is kept as it is (its order decides
what an evaluation reads first).
"""

from __future__ import annotations

from dataclasses import replace

from . import ir
from .encode_cone import Operator
from .poly import Poly


def intern_task(task: ir.Task) -> ir.Task:
    """``task`` with equal polynomials and comparisons shared (the same values)."""
    table = _Table()
    return replace(
        task,
        actions=tuple(table.operator(a) for a in task.actions),
        events=tuple(table.operator(e) for e in task.events),
        processes=tuple(table.operator(p) for p in task.processes),
        goal=table.condition(task.goal),
    )


class _Table:
    def __init__(self) -> None:
        self.polys: dict[Poly, Poly] = {}
        self.compares: dict[tuple[str, Poly], ir.Compare] = {}

    def poly(self, poly: Poly) -> Poly:
        return self.polys.setdefault(poly, poly)

    def condition(self, cond: ir.Condition) -> ir.Condition:
        if isinstance(cond, ir.Compare):
            expr = self.poly(cond.expr)
            key = (cond.op, expr)
            if key not in self.compares:
                self.compares[key] = cond if expr is cond.expr else ir.Compare(cond.op, expr)
            return self.compares[key]
        if isinstance(cond, ir.Not):
            return ir.Not(self.condition(cond.item))
        if isinstance(cond, (ir.And, ir.Or)):
            return type(cond)(tuple(self.condition(c) for c in cond.items))
        return cond

    def effect(self, eff: ir.Effect) -> ir.Effect:
        if isinstance(eff, ir.NumericEffect):
            return replace(eff, expr=self.poly(eff.expr))
        if isinstance(eff, ir.ConditionalEffect):
            inner = tuple(self.effect(e) for e in eff.effects)
            return ir.ConditionalEffect(self.condition(eff.condition), inner)
        return eff

    def operator(self, op: Operator) -> Operator:
        fields = {
            "precondition": self.condition(op.precondition),
            "effects": tuple(self.effect(e) for e in op.effects),
        }
        if isinstance(op, ir.GroundProcess):
            fields["rates"] = tuple(replace(r, rate=self.poly(r.rate)) for r in op.rates)
        return replace(op, **fields)
