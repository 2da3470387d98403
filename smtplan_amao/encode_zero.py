"""Intervals: closed-form flow to the next happening and zero-crossing constraints.

For interval ``i`` (from ``out_i`` at ``t_i`` to ``t_{i+1}``, duration ``d``) every moving
fluent ``f`` gets the value of its trajectory ``f(d)``: linear in ``d`` with guarded
constant rates, a polynomial of ``d`` for chained flows. A comparison ``p OP 0`` of a
process or event precondition must not change sign strictly inside the interval:
with ``p(tau)`` its trajectory, the values at ``tau = 0`` and ``tau = d`` are not of
strictly opposite signs, and for polynomial motion the same holds for every
``tau``-derivative of ``p`` up to the linear one (no turn inside: ``p`` is monotone).
In the ``guarded`` style the constraint is required only when the Boolean literals of
the precondition's top-level conjunction hold on the interval (they are constant on
it); otherwise the condition is false throughout and the sign of ``p`` is irrelevant.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from . import ir
from .encode_flows import tau_degree, tau_derivative, trajectory
from .encode_terms import SymState, poly_term, smt_name
from .encoding_config import EncodingConfig
from .evaluate import compares_in
from .poly import Poly

if TYPE_CHECKING:
    from .encode_happening import HappeningEncoder
    from .encode_order import HappeningVars

Term = Any
Literal = tuple[str, bool]  # (atom, polarity)


def guard_literals(cond: ir.Condition) -> tuple[Literal, ...]:
    items = cond.items if isinstance(cond, ir.And) else (cond,)
    out: list[Literal] = []
    for item in items:
        if isinstance(item, ir.Atom):
            out.append((item.name, True))
        elif isinstance(item, ir.Not) and isinstance(item.item, ir.Atom):
            out.append((item.item.name, False))
    return tuple(out)


class ZeroCrossing:
    def __init__(
        self,
        enc: HappeningEncoder,
        task: ir.Task,
        field: dict[str, Poly],
        config: EncodingConfig,
    ) -> None:
        self.enc, self.config = enc, config
        depth = config.max_taylor_degree
        self.traj = {f: trajectory(Poly.var(f), field, depth) for f in sorted(field)}
        self.guards: dict[Poly, set[tuple[Literal, ...]]] = {}
        conditions = [p.precondition for p in task.processes] + [
            e.precondition for e in task.events
        ]
        for cond in conditions:
            lits = guard_literals(cond) if config.zero_crossing == "guarded" else ()
            for cmp in compares_in(cond):
                if cmp.expr.variables() & set(field):
                    self.guards.setdefault(cmp.expr, set()).add(lits)
        self.paths = {p: trajectory(p, field, depth) for p in self.guards}

    def interval(self, i: int, prev: HappeningVars, time: Term) -> SymState:
        """Flow from ``out_i`` to ``t_{i+1} = time``; returns the state reached there."""
        enc, b = self.enc, self.enc.b
        out = prev.state_out
        assert out is not None
        duration = b.add([time, b.mul([b.num(-1), prev.time])])
        look = enc.conds.lookup(out, duration)
        changed = {}
        for f, path in self.traj.items():
            var = b.real(smt_name(f"h{i + 1}.in", f))
            enc.require(b.cmp("=", var, poly_term(b, path, look, prev.acts)))
            changed[f] = var
        reached = SymState({**out.values, **changed})
        for poly in sorted(self.paths, key=str):
            self._stable(poly, out, reached, prev, duration)
        return reached

    def _stable(
        self, poly: Poly, out: SymState, reached: SymState, prev: HappeningVars, d: Term
    ) -> None:
        enc, b = self.enc, self.enc.b
        pairs = [(enc.conds.value(poly, out), enc.conds.value(poly, reached))]
        path = self.paths[poly]
        for _ in range(1, tau_degree(path)):
            path = tau_derivative(path)
            at0 = poly_term(b, path, enc.conds.lookup(out, b.num(0)), prev.acts)
            at_d = poly_term(b, path, enc.conds.lookup(out, d), prev.acts)
            pairs.append((at0, at_d))
        zero = b.num(0)
        checks = []
        for x, y in pairs:
            checks.append(b.not_(b.and_([b.cmp(">", x, zero), b.cmp("<", y, zero)])))
            checks.append(b.not_(b.and_([b.cmp("<", x, zero), b.cmp(">", y, zero)])))
        guard = b.or_([self._guard(lits, out) for lits in sorted(self.guards[poly])])
        enc.require(b.implies(guard, b.and_(checks)))

    def _guard(self, lits: tuple[Literal, ...], state: SymState) -> Term:
        b = self.enc.b
        terms = []
        for atom, positive in lits:
            value = state.values.get(atom, b.false)
            terms.append(value if positive else b.not_(value))
        return b.and_(terms)
