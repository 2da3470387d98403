"""The continuous part of one simulation step: process activity, limits, next change.

See the semantics in :mod:`smtplan_amao.validate`: a process is active after ``t``
when its precondition holds on ``(t, t + eps)`` under the flow it induces (iterated
to a fixpoint); an event is enabled at ``t`` when its precondition holds exactly at
``t`` or on ``(t, t + eps)``; the next happening in an interval is the first exact
root of a comparison along the trajectory at which either changes.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from . import ir
from .evaluate import ExactSigns, State, compares_in, exact_signs, holds_with
from .flows import Rates, UPoly, active_rates, advance, along, check_reads, trajectories
from .gates import gate, is_literal, open_ops, open_rests
from .identity import by_identity
from .poly import Poly
from .roots import Num, compare, exact_sign, normalize
from .roots_window import roots_in

MAX_SETTLE = 10


@dataclass(frozen=True)
class Dynamics:
    """The processes active from the current instant on, and their summed rates."""

    active: tuple[str, ...]
    rates: Rates


Signs = tuple[ExactSigns, Callable[[ir.Compare], int] | None]  # exact, right limit


def right_signs(
    state: State, rates: Rates, exact: Callable[[ir.Compare], int] | None = None
) -> Callable[[ir.Compare], int]:
    """``sign_of(compare)``: the sign of each comparison on ``(t, t + eps)``. Motion is
    continuous, so a comparison that is not zero now keeps its sign now (``exact``, the
    state's shared memo), as does one that reads no moving fluent; only one at zero
    under motion needs its trajectory (the first non-zero term of its series)."""
    check_reads(rates, state.values)
    moving = frozenset(rates)
    now = exact or exact_signs(state)
    memo: dict[Poly, int] = {}
    traj: dict[str, UPoly] = {}  # built at the first comparison that needs it

    def sign_of(cmp: ir.Compare) -> int:
        found = memo.get(cmp.expr)
        if found is None:
            found = now(cmp)
            if found == 0 and cmp.expr.variables() & moving:
                if not traj:
                    traj.update(trajectories(rates, state.values))
                found = _first_sign(along(cmp.expr, traj, state.values))
            memo[cmp.expr] = found
        return found

    return sign_of


def _first_sign(path: UPoly) -> int:
    """Sign of a polynomial in tau just after 0: its lowest non-zero coefficient."""
    for c in path.coeffs:
        s = exact_sign(c)
        if s != 0:
            return s
    return 0


def holds_right(cond: ir.Condition, state: State, rates: Rates) -> bool:
    """Truth of ``cond`` on ``(t, t + eps)`` under the flow ``rates``."""
    return holds_with(cond, state, right_signs(state, rates))


def event_enabled(event: ir.GroundEvent, state: State, dyn: Dynamics) -> bool:
    """Exactly true now, or true just after now (the infimum of its true set)."""
    return bool(enabled_events([event], state, dyn))


def enabled_events(
    events: Sequence[ir.GroundEvent],
    state: State,
    dyn: Dynamics,
    signs: Signs | None = None,
    rests: Sequence[ir.Condition | None] | None = None,
) -> list[ir.GroundEvent]:
    """The events enabled at ``state`` (one shared trajectory for all of them); ``signs``:
    the exact and right-limit signs there, if the caller has them already; ``rests``:
    the events' residuals when their gates are open (:func:`gates.open_rests`), read in
    place of their preconditions."""
    exact, sign_of = signs or _signs(state, dyn)
    found = []
    conds = [e.precondition for e in events] if rests is None else rests
    for e, cond in zip(events, conds, strict=True):
        if cond is None:
            found.append(e)
            continue
        now, at_zero = exact.holds(cond)
        # only a reading that met a comparison at zero can differ just after now
        if now or (at_zero and sign_of is not None and holds_with(cond, state, sign_of)):
            found.append(e)
    return found


def enabled_across(
    events: Sequence[ir.GroundEvent], now: State, right: State, signs: Signs
) -> list[ir.GroundEvent]:
    """The events enabled at an instant whose state is ``now`` exactly and ``right``
    just after it (the Boolean effects of the processes that run from it on): exactly
    true on ``now``, or true on ``right`` under the motion (``signs``, read on
    ``right``, whose values are those of ``now``)."""
    exact, sign_of = signs
    at_now, after = exact_signs(now), sign_of or exact
    return [
        e
        for e in events
        if holds_with(e.precondition, now, at_now) or holds_with(e.precondition, right, after)
    ]


def _signs(state: State, dyn: Dynamics) -> Signs:
    exact = exact_signs(state)
    return exact, right_signs(state, dyn.rates, exact) if dyn.rates else None


def settle(task: ir.Task, state: State) -> Dynamics | None:
    """The fixpoint of process activity at ``state``; None if it does not settle."""
    found = settle_with_signs(task, state)
    return None if found is None else found[0]


def settle_with_signs(task: ir.Task, state: State) -> tuple[Dynamics, Signs] | None:
    """:func:`settle`, with the signs at ``state`` under the settled motion (the events'
    reading there needs the same ones: see :func:`enabled_events`)."""
    exact = exact_signs(state)
    # the others are off whatever the motion; the open gates' atoms are not read again
    gated = open_rests(task.processes, state.true)
    readings = [
        (p, rest, *((True, False) if rest is None else exact.holds(rest))) for p, rest in gated
    ]
    active = tuple(p.name for p, _, now, _ in readings if now)
    # a process whose reading met no comparison at zero has that truth under any motion
    doubtful = any(at_zero for _, _, _, at_zero in readings)
    for _ in range(MAX_SETTLE):
        rates = rates_of(task, active)
        sign_of = right_signs(state, rates, exact)
        if not doubtful:
            return Dynamics(active, rates), (exact, sign_of if rates else None)
        now = tuple(
            p.name
            for p, rest, truth, at_zero in readings
            if (holds_with(rest, state, sign_of) if at_zero else truth)
        )
        if now == active:
            return Dynamics(active, rates), (exact, sign_of if rates else None)
        active = now
    return None


_RATES: dict[tuple[int, tuple[str, ...]], tuple[Any, Rates]] = {}
_RATES_SIZE = 4096


def rates_of(task: ir.Task, active: Sequence[str]) -> Rates:
    """The summed rates of the processes named ``active`` (one dict per set of active
    processes of a task, shared: never changed by its readers)."""
    key = (id(task.processes), tuple(active))
    found = _RATES.get(key)
    if found is not None and found[0] is task.processes:
        return found[1]
    names = set(active)
    rates = active_rates(p for p in task.processes if p.name in names)
    if len(_RATES) >= _RATES_SIZE:
        _RATES.clear()
    _RATES[key] = (task.processes, rates)
    return rates


def next_change(
    task: ir.Task, state: State, dyn: Dynamics, horizon: Num
) -> tuple[Num, State] | None:
    """Earliest ``tau`` in ``(0, horizon]`` at which an event or a process switches,
    with the state reached then."""
    if not dyn.rates:
        return None
    traj = trajectories(dyn.rates, state.values)
    for tau, crossing in _candidates(task, state, traj, horizon):
        values = advance(traj, state.values, tau)
        later = state.with_values({**values, **_snapped(crossing, values)})
        if _changes_at(task, later, dyn):
            return tau, later
    return None


def _snapped(crossing: set[Poly], values: dict[str, Num]) -> dict[str, Num]:
    """Exact rational values for the fluents that reach a threshold at this root.

    ``tau`` is a root of ``a * f + b`` along the trajectory, so ``f`` is exactly
    ``-b / a`` there; its computed value is the same number written as nested radicals
    (MCUA, after events at irrational instants), whose comparison with the threshold
    would need an exact zero test, the validator's slowest step."""
    out: dict[str, Num] = {}
    for expr in crossing:
        fluent = _single_fluent(expr)
        if fluent is not None and not isinstance(values.get(fluent), Fraction):
            a = expr.terms[((fluent, 1),)]
            out[fluent] = -expr.terms.get((), Fraction(0)) / a
    return out


def _single_fluent(expr: Poly) -> str | None:
    """``f`` when ``expr`` is ``a * f + b`` with rational ``a != 0`` and ``b``."""
    linear = [m for m in expr.terms if m]
    if len(linear) != 1 or len(linear[0]) != 1 or linear[0][0][1] != 1:
        return None
    return linear[0][0][0]


def maybe(cond: ir.Condition, state: State) -> bool | None:
    """Three-valued truth with every comparison unknown (None): the Boolean part only."""
    return _boolean_part(cond)(state.true)


@by_identity()  # asked of every operator at every step of a simulation
def _boolean_part(cond: ir.Condition) -> Callable[[frozenset[str]], bool | None]:
    if isinstance(cond, ir.Truth):
        fixed = cond.value
        return lambda true: fixed
    if isinstance(cond, ir.Atom):
        name = cond.name
        return lambda true: name in true
    if isinstance(cond, ir.Compare):
        return lambda true: None
    if isinstance(cond, ir.Not):
        inner = _boolean_part(cond.item)
        return lambda true: None if (x := inner(true)) is None else not x
    if isinstance(cond, ir.And) and all(
        is_literal(c) or isinstance(c, ir.Compare) for c in cond.items
    ):
        # the common precondition, a conjunction of flags and comparisons: two set tests
        need, shut = gate(cond)
        rest = None if any(isinstance(c, ir.Compare) for c in cond.items) else True
        return lambda true: rest if need <= true and shut.isdisjoint(true) else False
    if isinstance(cond, (ir.And, ir.Or)):
        parts, decisive = tuple(_boolean_part(c) for c in cond.items), isinstance(cond, ir.Or)

        def junction(true: frozenset[str]) -> bool | None:
            unknown = False
            for part in parts:  # the value that decides the connective, or unknown
                found = part(true)
                if found is decisive:
                    return decisive
                unknown = unknown or found is None
            return None if unknown else not decisive

        return junction
    raise TypeError(f"not a condition: {cond!r}")


def _candidates(
    task: ir.Task, state: State, traj: dict[str, UPoly], horizon: Num
) -> list[tuple[Num, set[Poly]]]:
    """Roots of the comparisons that can still matter (Boolean part undecided), each
    with the comparisons' expressions that vanish there."""
    gated = [*open_ops(task.events, state.true), *open_ops(task.processes, state.true)]
    live = [op.precondition for op in gated if maybe(op.precondition, state) is None]
    exprs = {c.expr for cond in live for c in compares_in(cond)}
    moving = set(traj)
    found: list[tuple[Num, Poly]] = []
    for expr in exprs:
        if not expr.variables() & moving:
            continue
        try:
            path = along(expr, traj, state.values)
        except ZeroDivisionError:  # its guard (divisor != 0) is false on the whole interval
            continue
        found.extend((root, expr) for root in roots_in(path.coeffs, 0, horizon))
    return _sort_distinct(found)


def _sort_distinct(found: list[tuple[Num, Poly]]) -> list[tuple[Num, set[Poly]]]:
    import functools

    ordered = sorted(found, key=functools.cmp_to_key(lambda x, y: compare(x[0], y[0])))
    out: list[tuple[Num, set[Poly]]] = []
    for root, expr in ordered:
        if out and compare(out[-1][0], root) == 0:
            out[-1][1].add(expr)
        else:
            out.append((root, {expr}))
    return out


def _changes_at(task: ir.Task, state: State, dyn: Dynamics) -> bool:
    # (an undecided Boolean part leaves a residual to read)
    events = [
        (e, rest)
        for e, rest in open_rests(task.events, state.true)
        if maybe(e.precondition, state) is None
    ]
    signs = _signs(state, dyn)  # one trajectory and one memo for events and processes
    if enabled_events([e for e, _ in events], state, dyn, signs, [r for _, r in events]):
        return True
    sign_of = signs[1] or right_signs(state, dyn.rates, signs[0])  # (rates: always, here)
    active = set(dyn.active)
    procs = [
        (p, rest)
        for p, rest in open_rests(task.processes, state.true)
        if maybe(p.precondition, state) is None
    ]
    return any((p.name in active) != holds_with(rest, state, sign_of) for p, rest in procs)


def state_at(task: ir.Task, happenings: Sequence[Any], time: Num) -> State:
    """The exact state at ``time`` given a trace (``.time``, ``.state``, ``.processes``).

    At a happening's time the state after it is returned; between happenings the
    state after the previous one flows under the processes active after it.
    """
    before = [h for h in happenings if compare(h.time, time) <= 0]
    if not before:
        raise ValueError(f"time {time} is before the start of the trace")
    last = before[-1]
    if compare(last.time, time) == 0:
        return last.state
    traj = trajectories(rates_of(task, last.processes), last.state.values)
    return last.state.with_values(advance(traj, last.state.values, normalize(time - last.time)))
