"""Pass: fold the atoms and fluents that keep their initial values in every run.

:mod:`constants` folds the fluents that no write can change, whatever the state. This
pass also reads the task's initial state: an operator whose precondition cannot hold
while the still variables keep their values never runs, so what only it writes is
still too (a greatest fixpoint, found as a least one: from the initial state, each
operator that may run adds the values it may write; an atom keeps one value, a fluent
is moved by any write that may change it). Conditions are read in three values (true,
false, unknown where a moved variable decides), so "may run" is sound.

A search of the goal agenda that holds the goals reached so far (``agenda_hold``) has
no actions that would move them: the links the chain's joints above them would carry
along are then still, and with them the processes that propagate their gravity, which
this pass drops from the formula.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace
from fractions import Fraction

from . import ir
from .constants import fold_task
from .encode_cone import reads
from .evaluate import compare_holds
from .poly import Poly, fluents_of
from .roots import exact_sign

Op = ir.GroundAction | ir.GroundProcess | ir.GroundEvent
Kleene = bool | None  # None: either, depending on variables that may move


class Reach:
    """What may happen from the initial state: each atom's possible values and the
    fluents that may move."""

    def __init__(self, task: ir.Task, actions: Iterable[ir.GroundAction] | None = None) -> None:
        self.known = {**task.static_values, **task.init_values}
        self.possible = {a: {a in task.init_true} for a in task.atoms}
        self.fixed_true = task.init_true | task.static_true
        self.moved: set[str] = set()
        ops: list[Op] = [*(task.actions if actions is None else actions)]
        ops += [*task.processes, *task.events]
        readers: dict[str, list[Op]] = {}
        for op in ops:
            for v in set().union(*(fluents_of(r) for r in reads(op))):
                readers.setdefault(v, []).append(op)
        todo = list(reversed(ops))
        while todo:
            op = todo.pop()
            if self.truth(op.precondition) is False:
                continue
            for v in self._apply(op):
                todo.extend(readers.get(v, ()))

    def still(self) -> tuple[dict[str, bool], dict[str, Fraction]]:
        """The atoms that keep one value and the fluents never moved, with their values."""
        atoms = {a: next(iter(s)) for a, s in self.possible.items() if len(s) == 1}
        values = {f: v for f, v in self.known.items() if f not in self.moved}
        return atoms, values

    def truth(self, c: ir.Condition) -> Kleene:
        if isinstance(c, ir.Truth):
            return c.value
        if isinstance(c, ir.Atom):
            s = self.possible.get(c.name)
            if s is None:
                return c.name in self.fixed_true
            return next(iter(s)) if len(s) == 1 else None
        if isinstance(c, ir.Compare):
            return self._compare(c)
        if isinstance(c, ir.Not):
            inner = self.truth(c.item)
            return None if inner is None else not inner
        parts = [self.truth(i) for i in c.items]  # type: ignore[union-attr]
        absorbing = isinstance(c, ir.Or)  # an Or is decided by a true part, an And by a false one
        if absorbing in parts:
            return absorbing
        return None if None in parts else not absorbing

    def _compare(self, c: ir.Compare) -> Kleene:
        value = self._value(c.expr)
        if value is None:
            return None
        if value is ZeroDivisionError:
            return False  # a comparison on a quotient by zero is false
        return compare_holds(c.op, exact_sign(value))

    def _value(self, p: Poly) -> object:
        """The value of ``p`` if no variable of it may move (ZeroDivisionError for a
        quotient by zero), else None."""
        names = set().union(*(fluents_of(v) for v in p.variables()))
        if names & self.moved or not names <= self.known.keys():
            return None
        try:
            return p.evaluate(self.known)
        except ZeroDivisionError:
            return ZeroDivisionError

    def _apply(self, op: Op) -> list[str]:
        """Add what ``op`` may write; the variables that changed."""
        out: list[str] = []
        for e in _flat(op.effects, self):
            if isinstance(e, ir.BoolEffect):
                s = self.possible.setdefault(e.atom, {e.atom in self.fixed_true})
                if e.value not in s:
                    s.add(e.value)
                    out.append(e.atom)
            elif e.fluent not in self.moved and not self._keeps(e):
                self.moved.add(e.fluent)
                out.append(e.fluent)
        if isinstance(op, ir.GroundProcess):
            for r in op.rates:
                if r.fluent not in self.moved and self._value(r.rate) != 0:
                    self.moved.add(r.fluent)
                    out.append(r.fluent)
        return out

    def _keeps(self, e: ir.NumericEffect) -> bool:
        """Whether the write leaves the fluent's value as it is (the values read still)."""
        if e.fluent not in self.known:
            return False
        value = self._value(e.expr)
        if value is None or value is ZeroDivisionError:
            return False
        if e.op == "assign":
            return value == self.known[e.fluent]
        return value == (0 if e.op in ("increase", "decrease") else 1)


def _flat(effects: tuple[ir.Effect, ...], reach: Reach) -> list[ir.BoolEffect | ir.NumericEffect]:
    """The effects that may take place: those under a condition that may hold."""
    out: list = []
    for e in effects:
        if isinstance(e, ir.ConditionalEffect):
            if reach.truth(e.condition) is not False:
                out += _flat(e.effects, reach)
        else:
            out.append(e)
    return out


def still_values(
    task: ir.Task, actions: Iterable[ir.GroundAction] | None = None
) -> tuple[dict[str, bool], dict[str, Fraction]]:
    """The atoms and fluents of ``task`` that keep their initial values (with only
    ``actions``, if given)."""
    return Reach(task, actions).still()


def fold_still(task: ir.Task) -> ir.Task:
    """``task`` with its still atoms and fluents folded into static values, and the
    operators that never run dropped (events stay: one whose precondition may hold
    must still be seen to fire)."""
    atoms, values = still_values(task)
    atoms = {a: v for a, v in atoms.items() if a in set(task.atoms)}
    values = {f: v for f, v in values.items() if f in set(task.fluents)}
    if not atoms and not values:
        return task
    folded = fold_task(task, values, atoms)
    return replace(
        folded,
        atoms=tuple(a for a in folded.atoms if a not in atoms),
        init_true=folded.init_true - atoms.keys(),
        static_true=folded.static_true | {a for a, v in atoms.items() if v},
    )
