"""A goal agenda's search that holds the goals reached so far (``agenda_hold``).

The later searches of an agenda carry the whole chain above the link they are for: every
joint above it may turn, and every ancestor's gravity propagates to it (182 propagation
processes per search at 32 links). Holding the goals already reached removes the actions
that would move them: then the links above are still (:mod:`still`), and so are the
processes that would carry them, which the encoder folds away. Such a search is smaller
and may miss a plan that moves a reached goal and brings it back; the agenda's complete
search stays behind it.

Which actions: first every action that writes a variable the reached goals read, or that
may enable (an atom written with the sign a precondition reads it with, or a numeric
fluent compared) an event or process that writes one of them, closed over the events and
processes that may enable those; then, one operator schema at a time, those whose return
keeps every such variable still (an action that releases a link at rest: its gravity
cannot start).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from . import ir
from .encode_cone import cond_vars, writes
from .evaluate import State, UndefinedFluent, holds
from .prune import flat_effects
from .still import Reach

Op = ir.GroundAction | ir.GroundProcess | ir.GroundEvent
Literal = tuple[str, bool | None]  # an atom read true / false, or a fluent compared (None)


class HeldParts:
    """:func:`held_task` of each search of an agenda, found once (a pass after a
    restart asks the same searches again), by the search's key (start and goal)."""

    def __init__(self) -> None:
        self.found: dict[tuple, ir.Task] = {}

    def __call__(
        self, part: ir.Task, key: tuple, reached: list[ir.Condition], group: Iterable[ir.Condition]
    ) -> ir.Task:
        if key not in self.found:
            self.found[key] = held_task(part, reached, group)
        return self.found[key]


def held_task(
    part: ir.Task, reached: Iterable[ir.Condition], group: Iterable[ir.Condition]
) -> ir.Task:
    """``part`` without the actions that would move the ``reached`` goals' variables
    that can be kept still, unless the new ``group``'s would then be still too:
    ``part`` as it is then, and when the reached goals do not hold at its start."""
    held = tuple(reached)
    if not held or not _holds(held, part):
        return part
    index = _index(part)
    read = set().union(*(cond_vars(c) for c in held))
    keep = _stoppers(part, index.movers(read))
    found = _dropped(part, _holdable(part, read, keep), keep)
    if found is None:
        return part
    dropped, still = found
    if set().union(*(cond_vars(c) for c in group)) & still:
        return part  # the group could not be reached
    return replace(part, actions=tuple(_without(part, dropped)))


def _dropped(
    part: ir.Task, protected: set[str], keep: set[ir.GroundAction]
) -> tuple[set[ir.GroundAction], set[str]] | None:
    """The actions but ``keep`` that may move ``protected``, less each schema whose
    return keeps them still, and the variables still without them; None if
    ``protected`` moves without those actions too."""
    dropped = _index(part).movers(protected) - keep
    still = _still(part, dropped, protected) if dropped else None
    if still is None:
        return None
    for schema in sorted({_schema(a) for a in dropped}):
        back = {a for a in dropped if _schema(a) != schema}
        if (kept := _still(part, back, protected)) is not None:
            dropped, still = back, kept
    return dropped, still


def _holds(held: tuple[ir.Condition, ...], part: ir.Task) -> bool:
    state = _start(part)
    return all(_true(c, state) for c in held)


def _holdable(part: ir.Task, read: set[str], keep: set[ir.GroundAction]) -> set[str]:
    """The variables of ``read`` that stay still without the actions but ``keep`` that
    may move them (not, say, the angle of a link falling under gravity: its goal may
    hold on)."""
    atoms, values = Reach(part, _without(part, _index(part).movers(read) - keep)).still()
    return {v for v in read if v in atoms or v in values}


def _stoppers(part: ir.Task, actions: set[ir.GroundAction]) -> set[ir.GroundAction]:
    """The ``actions`` that may stop a process running at the start (the stop of a
    rotation that a search began): held back, the world could only run on."""
    state = _start(part)
    running: set[Literal] = set()
    for p in part.processes:
        if _true(p.precondition, state):
            running |= _literals(p.precondition, True)
    return {
        a
        for a in actions
        if _true(a.precondition, state)
        and any(
            isinstance(e, ir.BoolEffect) and (e.atom, not e.value) in running
            for e in flat_effects(a.effects)
        )
    }


def _start(part: ir.Task) -> State:
    return State(part.init_true | part.static_true, {**part.static_values, **part.init_values})


def _true(c: ir.Condition, state: State) -> bool:
    try:
        return holds(c, state)
    except UndefinedFluent:
        return False


def _without(part: ir.Task, dropped: set[ir.GroundAction]) -> list[ir.GroundAction]:
    return [a for a in part.actions if a not in dropped]


def _still(part: ir.Task, dropped: set[ir.GroundAction], protected: set[str]) -> set[str] | None:
    """The variables still without ``dropped``, if every protected one is; else None."""
    atoms, values = Reach(part, _without(part, dropped)).still()
    still = atoms.keys() | values.keys()
    return still if protected <= still else None


class _Index:
    """Who writes what, and who makes which literal, for one task's operators (the
    same for every search of an agenda: the searches share them)."""

    def __init__(self, part: ir.Task) -> None:
        self.ops = (part.actions, part.processes, part.events)
        self.writers: dict[str, list[Op]] = {}  # a variable -> the happenings writing it
        self.makers: dict[Literal, list[Op]] = {}  # a literal -> the operators making it
        for op in [*part.processes, *part.events, *part.actions]:
            for v in writes(op):
                if not isinstance(op, ir.GroundAction):
                    self.writers.setdefault(v, []).append(op)
            for lit in _made(op):
                self.makers.setdefault(lit, []).append(op)
        self.memo: dict[frozenset[str], set[ir.GroundAction]] = {}

    def movers(self, targets: set[str]) -> set[ir.GroundAction]:
        """The actions that write a variable of ``targets`` or make a literal that may
        enable (closed over the events and processes that make such literals) one of
        its writers."""
        key = frozenset(targets)
        if key not in self.memo:
            self.memo[key] = self._movers(key)
        return self.memo[key]

    def _movers(self, targets: frozenset[str]) -> set[ir.GroundAction]:
        out: set[ir.GroundAction] = set()
        todo: list[Op] = []
        for v in targets:
            todo += self.writers.get(v, [])
            for lit in ((v, None), (v, True), (v, False)):  # the actions writing it
                out |= {a for a in self.makers.get(lit, []) if isinstance(a, ir.GroundAction)}
        seen: set[Literal] = set()
        done: set[int] = set()
        while todo:
            op = todo.pop()
            if id(op) in done:
                continue
            done.add(id(op))
            for lit in _literals(op.precondition, True) - seen:
                seen.add(lit)
                for maker in self.makers.get(lit, []):
                    if isinstance(maker, ir.GroundAction):
                        out.add(maker)
                    else:
                        todo.append(maker)
        return out


_INDEX: list[_Index] = []  # the last task's (an agenda asks for one task at a time)


def _index(part: ir.Task) -> _Index:
    ops = (part.actions, part.processes, part.events)
    if not _INDEX or any(a is not b for a, b in zip(_INDEX[0].ops, ops, strict=True)):
        _INDEX[:] = [_Index(part)]
    return _INDEX[0]


def _made(op: Op) -> list[Literal]:
    """The literals ``op`` may make: atoms with the value written, fluents written."""
    out: list[Literal] = []
    for e in flat_effects(op.effects):
        if isinstance(e, ir.BoolEffect):
            out.append((e.atom, e.value))
        elif isinstance(e, ir.NumericEffect):
            out.append((e.fluent, None))
    if isinstance(op, ir.GroundProcess):
        out += [(r.fluent, None) for r in op.rates]
    return out


def _literals(c: ir.Condition, sign: bool) -> set[Literal]:
    """The atoms ``c`` reads, each with the value that makes it true under ``sign``, and
    the fluents it compares."""
    if isinstance(c, ir.Atom):
        return {(c.name, sign)}
    if isinstance(c, ir.Compare):
        return {(v, None) for v in cond_vars(c)}
    if isinstance(c, ir.Not):
        return _literals(c.item, not sign)
    if isinstance(c, (ir.And, ir.Or)):
        return set().union(*(_literals(i, sign) for i in c.items))
    return set()


def _schema(action: ir.GroundAction) -> str:
    """The lifted operator's name: ``(start-increase l1 l2 v)`` -> ``start-increase``."""
    return action.name.strip("()").split(" ")[0]
