"""Wraps inside an interval: a fluent kept in ``[lo, hi]`` by events, without happenings.

A *wrap fluent* ``x`` is one that only wrap events write: an event whose precondition is
a conjunction of one comparison ``x > hi`` or ``x >= hi`` (upward; ``x < lo``, ``x <= lo``
downward) and *token* literals, and whose effects are ``(assign x lo)`` or ``(decrease x
hi-lo)`` (resp. ``hi``, ``increase``) and flipping the token literals. The tokens are
restored at once by *reset* events (precondition: the flipped literals; effect: restore
them) and read or written by nothing else, so a wrap leaves the state as it found it
except for ``x -= hi - lo``: the AMAO angles at 0/360 in both formulations, and the
paper's own domains at 0/359 with a two-atom token per link. ``x`` must move linearly
and no rate may read it; every other comparison that reads ``x`` reads nothing else and
is linear.

With the switch ``wrap_in_interval``, interval ``i`` may carry one wrap of ``x`` in each
direction's Boolean ``wrapup.i.x`` / ``wrapdown.i.x`` (pure linear real arithmetic, no
integers): the fluent's value at the next happening is its trajectory minus (plus) the
period. Such a wrap is exact only if nothing else notices it. A comparison over ``x`` is
*transparent* to an upward wrap when its truth is the same just before ``hi``, where the
validator settles processes (just after ``hi`` on the raw motion) and just after ``lo``;
for an event's comparison also exactly at ``hi`` and at ``lo`` (enabled means "now or
just after"). A wrap is allowed only while every precondition holding a comparison that
is not transparent is false on the interval (its guard literals are false), and every
comparison keeps its sign on both pieces of the interval (before and after the jump).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from . import ir
from .encode_cone import cond_vars, effect_writes
from .encode_flows import tau_degree, trajectory
from .evaluate import compare_holds, compares_in
from .poly import Poly
from .simplify import conjuncts


@dataclass(frozen=True)
class Wrap:
    fluent: str
    lo: Fraction
    hi: Fraction
    up: str | None  # the upward wrap event's name (``x > hi`` -> ``x := lo``)
    down: str | None  # the downward one (``x < lo`` -> ``x := hi``)
    tokens: frozenset[tuple[str, bool]]  # (atom, polarity) literals the wrap requires

    @property
    def period(self) -> Fraction:
        return self.hi - self.lo


@dataclass(frozen=True)
class _WrapEvent:
    direction: str  # "up" or "down"
    threshold: Fraction
    value: Fraction
    tokens: frozenset[tuple[str, bool]]


def find_wraps(task: ir.Task, field: dict[str, Poly], max_degree: int) -> dict[str, Wrap]:
    """Every wrap fluent of ``task`` (see the module's text), by name."""
    writers: dict[str, list[ir.GroundEvent]] = {}
    for ev in task.events:
        for name in effect_writes(ev.effects):
            writers.setdefault(name, []).append(ev)
    rate_reads = {v for p in task.processes for r in p.rates for v in r.rate.variables()}
    mixed = _mixed_reads(task)
    found: dict[str, Wrap] = {}
    for x in sorted(field):
        if x in rate_reads or x in mixed:
            continue
        if tau_degree(trajectory(Poly.var(x), field, max_degree)) != 1:
            continue
        wrap = _wrap_of(x, writers.get(x, []))
        if wrap and _tokens_private(task, wrap):
            found[x] = wrap
    return found


def _wrap_of(x: str, events: list[ir.GroundEvent]) -> Wrap | None:
    parsed = [(_parse_event(ev, x), ev.name) for ev in events]
    if not parsed or any(p is None for p, _ in parsed):
        return None
    ups = [(p, n) for p, n in parsed if p and p.direction == "up"]
    downs = [(p, n) for p, n in parsed if p and p.direction == "down"]
    if len(ups) > 1 or len(downs) > 1:
        return None
    up, down = (ups[0] if ups else None), (downs[0] if downs else None)
    lo = up[0].value if up else down[0].threshold  # type: ignore[index]
    hi = up[0].threshold if up else down[0].value  # type: ignore[index]
    if down and (down[0].threshold != lo or down[0].value != hi):
        return None
    if hi <= lo:
        return None
    token_sets = {p.tokens for p, _ in parsed if p}
    if len(token_sets) != 1:
        return None
    tokens = token_sets.pop()
    return Wrap(x, lo, hi, up[1] if up else None, down[1] if down else None, tokens)


def _parse_event(ev: ir.GroundEvent, x: str) -> _WrapEvent | None:
    items = conjuncts(ev.precondition)
    cmps = [c for c in items if isinstance(c, ir.Compare)]
    tokens = _literals([c for c in items if not isinstance(c, ir.Compare)])
    if len(cmps) != 1 or tokens is None:
        return None
    cmp = cmps[0]
    root = _root(cmp.expr, x)
    if root is None or cmp.op not in ("<", "<=", ">", ">="):
        return None
    slope = cmp.expr.linear_coefficients()[x]
    direction = "up" if (cmp.op in (">", ">=")) == (slope > 0) else "down"
    assigns = [e for e in ev.effects if isinstance(e, ir.NumericEffect)]
    flips = frozenset((e.atom, not e.value) for e in ev.effects if isinstance(e, ir.BoolEffect))
    if len(assigns) != 1 or len(ev.effects) != 1 + len(flips) or flips != tokens:
        return None
    eff = assigns[0]
    if eff.fluent != x or not eff.expr.is_constant():
        return None
    value = _value_after(eff.op, eff.expr.constant_value(), root, direction)
    if value is None or (direction == "up") != (value < root):
        return None
    return _WrapEvent(direction, root, value, tokens)


def _value_after(op: str, amount: Fraction, root: Fraction, direction: str) -> Fraction | None:
    """The value a wrap leaves at the crossing instant (where ``x`` equals ``root``):
    ``(assign x v)``, or ``(decrease x p)`` upward, ``(increase x p)`` downward."""
    if op == "assign":
        return amount
    if (op, direction) == ("decrease", "up"):
        return root - amount
    if (op, direction) == ("increase", "down"):
        return root + amount
    return None


def _literals(items: list[ir.Condition]) -> frozenset[tuple[str, bool]] | None:
    """``(atom, polarity)`` of a list of atoms and negated atoms, or None."""
    out = set()
    for item in items:
        if isinstance(item, ir.Atom):
            out.add((item.name, True))
        elif isinstance(item, ir.Not) and isinstance(item.item, ir.Atom):
            out.add((item.item.name, False))
        else:
            return None
    return frozenset(out)


@lru_cache(maxsize=1 << 14)  # each search's cone asks again about the same comparisons
def _root(expr: Poly, x: str) -> Fraction | None:
    """The root of ``expr`` when it is ``a * x + c`` with ``a != 0``, else None."""
    if expr.variables() != {x} or not expr.is_linear():
        return None
    slope = expr.linear_coefficients()[x]
    return -(expr - Poly.var(x) * slope).constant_value() / slope


def _mixed_reads(task: ir.Task) -> set[str]:
    """The fluents some process or event comparison reads other than as ``a * x + c``
    (beside other fluents, or not linearly): those cannot wrap inside an interval."""
    out: set[str] = set()
    for op in (*task.processes, *task.events):
        for c in compares_in(op.precondition):
            out.update(x for x in c.expr.variables() if _root(c.expr, x) is None)
    return out


def _tokens_private(task: ir.Task, wrap: Wrap) -> bool:
    """The token literals are flipped only by wrap events (of any fluent) and restored only
    by reset events (precondition: the flipped literals; effect: restore them); nothing
    but those events reads them, and no action or process writes them."""
    atoms = {a for a, _ in wrap.tokens}
    if not atoms:  # (no literal for anything else to touch)
        return True
    for ev in task.events:
        if not atoms & (cond_vars(ev.precondition) | effect_writes(ev.effects)):
            continue
        if not _is_reset(ev, wrap.tokens) and not _flips_tokens(ev, wrap.tokens):
            return False
    others = [*task.actions, *task.processes]
    if any(atoms & effect_writes(o.effects) for o in others):
        return False
    return not any(atoms & cond_vars(p.precondition) for p in task.processes)


def settles_in_range(task: ir.Task, wrap: Wrap) -> bool:
    """Is the wrap fluent within ``[lo, hi]`` (its wrapped sides) in every state where no
    event is enabled? So when the tokens start ready and a reset event restores them
    whenever they are flipped (:func:`_tokens_private` checks who touches them, not that
    a reset exists), so above ``hi`` either the wrap or the reset is enabled."""
    if not wrap.tokens:
        return True
    ready = all((atom in task.init_true) == polarity for atom, polarity in wrap.tokens)
    return ready and any(_is_reset(ev, wrap.tokens) for ev in task.events)


def _is_reset(ev: ir.GroundEvent, tokens: frozenset[tuple[str, bool]]) -> bool:
    """``ev`` restores these tokens: precondition the flipped literals, effect restoring them."""
    flipped = frozenset((a, not v) for a, v in tokens)
    restore = {ir.BoolEffect(a, v) for a, v in tokens}
    return _literals(list(conjuncts(ev.precondition))) == flipped and set(ev.effects) == restore


def _flips_tokens(ev: ir.GroundEvent, tokens: frozenset[tuple[str, bool]]) -> bool:
    """``ev`` is a wrap event (of some fluent) with exactly these token literals."""
    fluents = [e.fluent for e in ev.effects if isinstance(e, ir.NumericEffect)]
    parsed = _parse_event(ev, fluents[0]) if len(fluents) == 1 else None
    return parsed is not None and parsed.tokens == tokens


@lru_cache(maxsize=1 << 14)  # ... and the same wraps
def transparent(cmp: ir.Compare, wrap: Wrap, direction: str, of_event: bool) -> bool:
    """Whether ``cmp`` (linear in the wrap fluent alone) cannot notice one wrap."""
    root = _root(cmp.expr, wrap.fluent)
    assert root is not None
    slope = cmp.expr.linear_coefficients()[wrap.fluent]
    start, end = (wrap.hi, wrap.lo) if direction == "up" else (wrap.lo, wrap.hi)
    toward = 1 if direction == "up" else -1  # the raw motion's direction at the jump
    points = [(start, -toward), (start, toward), (end, toward)]
    if of_event:
        points += [(start, 0), (end, 0)]
    truths = {
        compare_holds(cmp.op, _sign(slope * (at - root), slope * side)) for at, side in points
    }
    return len(truths) == 1


def _sign(value: Fraction, side: Fraction) -> int:
    """The sign of ``value + side * epsilon`` for a small positive epsilon."""
    if value:
        return 1 if value > 0 else -1
    return (side > 0) - (side < 0)
