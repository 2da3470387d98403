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
from .encode_wrap import Wrap, find_wraps, transparent
from .encoding_config import EncodingConfig
from .evaluate import compares_in
from .poly import Poly
from .simplify import conjuncts

if TYPE_CHECKING:
    from .encode_happening import HappeningEncoder
    from .encode_order import HappeningVars

Term = Any
Literal = tuple[str, bool]  # (atom, polarity)
Jumps = tuple[Any, Any]  # an interval's wrap flags of one fluent: (up, down), None if absent


def guard_literals(cond: ir.Condition) -> tuple[Literal, ...]:
    out: list[Literal] = []
    for item in conjuncts(cond):
        if isinstance(item, ir.Atom):
            out.append((item.name, True))
        elif isinstance(item, ir.Not) and isinstance(item.item, ir.Atom):
            out.append((item.item.name, False))
    return tuple(out)


Statics = tuple[dict, dict, dict, dict, dict]  # traj, guards, paths, wraps, blocking
_STATICS: dict[tuple[Any, ...], Statics] = {}
_STATICS_SIZE = 32


def _statics(task: ir.Task, field: dict[str, Poly], config: EncodingConfig) -> Statics:
    """What the intervals of ``task`` share: trajectories, guarded comparisons, wraps.

    Computed once per operators and flow (the key compares the operators by value:
    the cone builds them anew). A goal agenda's searches each have a cone of their
    own; what they share is memoised finer, per polynomial (``trajectory``) and per
    comparison (the wrap tests of ``encode_wrap``)."""
    depth = config.max_taylor_degree
    key = (task.processes, task.events, tuple(sorted(field.items())), depth)
    key += (config.zero_crossing, config.wrap_in_interval)
    found = _STATICS.get(key)
    if found is not None:
        return found
    traj = {f: trajectory(Poly.var(f), field, depth) for f in sorted(field)}
    guards: dict[Poly, set[tuple[Literal, ...]]] = {}
    conditions = [p.precondition for p in task.processes] + [e.precondition for e in task.events]
    for cond in conditions:
        lits = guard_literals(cond) if config.zero_crossing == "guarded" else ()
        for cmp in compares_in(cond):
            if cmp.expr.variables() & set(field):
                guards.setdefault(cmp.expr, set()).add(lits)
    paths = {p: trajectory(p, field, depth) for p in guards}
    wraps = find_wraps(task, field, depth) if config.wrap_in_interval else {}
    if len(_STATICS) >= _STATICS_SIZE:
        _STATICS.clear()
    found = _STATICS[key] = (traj, guards, paths, wraps, _blocking(task, wraps))
    return found


def _blocking(
    task: ir.Task, wraps: dict[str, Wrap]
) -> dict[tuple[str, str], set[tuple[Literal, ...]]]:
    """Per (wrap fluent, direction): the guards of preconditions that would notice it."""
    out: dict[tuple[str, str], set[tuple[Literal, ...]]] = {}
    ops = [(p, bool(p.effects)) for p in task.processes] + [(e, True) for e in task.events]
    for op, exact in ops:
        for cmp in compares_in(op.precondition):
            for x in sorted(cmp.expr.variables() & set(wraps)):
                wrap = wraps[x]
                for direction, own in (("up", wrap.up), ("down", wrap.down)):
                    if own is None or op.name == own:
                        continue
                    if not transparent(cmp, wrap, direction, exact):
                        lits = guard_literals(op.precondition)
                        out.setdefault((x, direction), set()).add(lits)
    return out


class ZeroCrossing:
    def __init__(
        self,
        enc: HappeningEncoder,
        task: ir.Task,
        field: dict[str, Poly],
        config: EncodingConfig,
    ) -> None:
        self.enc, self.config = enc, config
        # shared with other encoders of the same operators: read, never changed
        self.traj, self.guards, self.paths, self.wraps, self.blocking = _statics(
            task, field, config
        )

    def interval(self, i: int, prev: HappeningVars, time: Term) -> SymState:
        """Flow from ``out_i`` to ``t_{i+1} = time``; returns the state reached there."""
        enc, b = self.enc, self.enc.b
        out = prev.state_out
        assert out is not None
        duration = b.add([time, b.mul([b.num(-1), prev.time])])
        look = enc.conds.lookup(out, duration)
        changed = {}
        jumps: dict[str, Jumps] = {}  # the wrap flags of this interval, per wrap fluent
        for f, path in self.traj.items():
            var = b.real(smt_name(f"h{i + 1}.in", f))
            raw = poly_term(b, path, look, prev.acts)
            if f in self.wraps:
                raw, jumps[f] = self._wrapped(i, self.wraps[f], out, raw)
            enc.require(b.cmp("=", var, raw))
            changed[f] = var
        reached = SymState({**out.values, **changed})
        for poly in sorted(self.paths, key=str):
            self._stable(poly, out, reached, prev, duration, jumps)
        return reached

    def _wrapped(self, i: int, wrap: Wrap, out: SymState, raw: Term) -> tuple[Term, Jumps]:
        """The value after at most one wrap inside interval ``i``, with its conditions,
        and the wrap flags (up, down; None for a direction without a wrap event)."""
        enc, b = self.enc, self.enc.b
        x = out.values[wrap.fluent]
        tokens = self._guard(tuple(sorted(wrap.tokens)), out)
        terms, flags = [raw], []
        for direction, event in (("up", wrap.up), ("down", wrap.down)):
            if event is None:
                flags.append(None)
                continue
            flag = b.boolean(smt_name(f"wrap{direction}", i, wrap.fluent))
            flags.append(flag)
            shift = b.num(-wrap.period if direction == "up" else wrap.period)
            cross, back = (wrap.hi, "<") if direction == "up" else (wrap.lo, ">")
            beyond = ">" if direction == "up" else "<"
            after = b.add([raw, shift])
            blocked = [
                self._guard(g, out) for g in sorted(self.blocking.get((wrap.fluent, direction), ()))
            ]
            enc.require(
                b.implies(
                    flag,
                    b.and_(
                        [
                            b.cmp(back, x, b.num(cross)),
                            b.cmp(beyond, raw, b.num(cross)),
                            b.not_(b.cmp(beyond, after, b.num(cross))),
                            tokens,
                            *[b.not_(g) for g in blocked],
                        ]
                    ),
                )
            )
            terms.append(b.ite(flag, shift, b.num(0)))
        if flags[0] is not None and flags[1] is not None:
            enc.require(b.not_(b.and_([flags[0], flags[1]])))
        return b.add(terms), (flags[0], flags[1])

    def _stable(
        self,
        poly: Poly,
        out: SymState,
        reached: SymState,
        prev: HappeningVars,
        d: Term,
        jumps: dict[str, Jumps],
    ) -> None:
        enc, b = self.enc, self.enc.b
        pairs = [(enc.conds.value(poly, out), enc.conds.value(poly, reached))]
        jumped = sorted(poly.variables() & set(self.wraps))
        if jumped:  # linear in one wrap fluent: the sign is kept on both pieces
            pairs = self._pieces(poly, self.wraps[jumped[0]], out, reached, jumps[jumped[0]])
        path = self.paths[poly]
        for _ in range(1, tau_degree(path)):
            path = tau_derivative(path)
            at0 = poly_term(b, path, enc.conds.lookup(out, b.num(0)), prev.acts)
            at_d = poly_term(b, path, enc.conds.lookup(out, d), prev.acts)
            pairs.append((at0, at_d))
        checks = [c for x, y, *when in pairs for c in self._no_crossing(x, y, when)]
        guard = b.or_([self._guard(lits, out) for lits in sorted(self.guards[poly])])
        enc.require(b.implies(guard, b.and_(checks)))

    def _no_crossing(self, x: Term, y: Term, when: list[Term]) -> list[Term]:
        """``x`` and ``y`` are not of strictly opposite signs (if ``when`` holds)."""
        b, zero = self.enc.b, self.enc.b.num(0)
        return [
            b.not_(b.and_([*when, b.cmp(">", x, zero), b.cmp("<", y, zero)])),
            b.not_(b.and_([*when, b.cmp("<", x, zero), b.cmp(">", y, zero)])),
        ]

    def _pieces(
        self, poly: Poly, wrap: Wrap, out: SymState, reached: SymState, flags: Jumps
    ) -> list[tuple[Term, ...]]:
        """Sign pairs of ``poly`` over interval ``i`` with its possible wrap: the whole
        interval without a wrap, else from the start to the jump and from it to the end."""
        b, conds = self.enc.b, self.enc.conds
        start, end = conds.value(poly, out), conds.value(poly, reached)
        up, down = flags
        at = {v: b.num(poly.evaluate({wrap.fluent: v})) for v in (wrap.lo, wrap.hi)}
        flags = [f for f in (up, down) if f is not None]
        pairs: list[tuple[Term, ...]] = [(start, end, b.not_(b.or_(flags)))]
        for flag, (first, second) in ((up, (wrap.hi, wrap.lo)), (down, (wrap.lo, wrap.hi))):
            if flag is not None:
                pairs += [(start, at[first], flag), (at[second], end, flag)]
        return pairs

    def _guard(self, lits: tuple[Literal, ...], state: SymState) -> Term:
        b = self.enc.b
        terms = []
        for atom, positive in lits:
            value = state.values.get(atom, b.false)
            terms.append(value if positive else b.not_(value))
        return b.and_(terms)
