"""The Boolean gates of ground preconditions: the atoms a condition needs true or false.

A ground task of the AMAO domains has hundreds of processes and dozens of events, each
guarded by a flag at the top level of its precondition (a rotation in progress, a link
free to move, a wrap armed); at any instant few of those flags hold. The simulator asks
which preconditions hold at every level of every cascade: indexing the operators by one
atom of their gate, it evaluates only those whose Boolean part can hold. A closed gate
means the precondition is false, exactly as :func:`evaluate.holds_with` would find it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from . import ir
from .identity import by_identity
from .simplify import conjuncts


@dataclass(frozen=True)
class Gates:
    """Operators (events or processes) indexed by the atoms their preconditions need."""

    ops: Sequence[Any]
    needs: tuple[tuple[frozenset[str], frozenset[str]], ...]  # (true, false) per operator
    by_atom: dict[str, tuple[int, ...]]  # a watched atom -> the operators watching it
    ungated: tuple[int, ...]  # operators that need no atom true
    rests: tuple[ir.Condition | None, ...]  # what is left to read of each (``residual``)

    def open(self, true: frozenset[str]) -> list[Any]:
        """The operators whose gate is open in a state with atoms ``true``, in order."""
        ops = self.ops
        return [ops[i] for i in self._open(true)]

    def open_rests(self, true: frozenset[str]) -> list[tuple[Any, ir.Condition | None]]:
        """:meth:`open`, each operator with the residual of its precondition."""
        ops, rests = self.ops, self.rests
        return [(ops[i], rests[i]) for i in self._open(true)]

    def _open(self, true: frozenset[str]) -> list[int]:
        found = list(self.ungated)
        for atom in true:
            found.extend(self.by_atom.get(atom, ()))
        found.sort()
        needs = self.needs
        return [i for i in found if needs[i][0] <= true and not needs[i][1] & true]


def gate(cond: ir.Condition) -> tuple[frozenset[str], frozenset[str]]:
    """The atoms the top-level conjuncts of ``cond`` need true and need false."""
    pos = {c.name for c in conjuncts(cond) if isinstance(c, ir.Atom)}
    neg = {
        c.item.name
        for c in conjuncts(cond)
        if isinstance(c, ir.Not) and isinstance(c.item, ir.Atom)
    }
    return frozenset(pos), frozenset(neg)


@by_identity()  # one object per precondition: its compiled test is shared by every search
def residual(cond: ir.Condition) -> ir.Condition | None:
    """What is left to read of ``cond`` once its gate is open: its top-level conjuncts
    but the gate's literals, in order; None if nothing is (most processes of a ground
    AMAO task need one flag and nothing else)."""
    rest = tuple(c for c in conjuncts(cond) if not is_literal(c))
    if not rest:
        return None
    if len(rest) == 1:
        return rest[0]
    return cond if len(rest) == len(conjuncts(cond)) else ir.And(rest)


def is_literal(cond: ir.Condition) -> bool:
    """An atom or a negated atom."""
    return isinstance(cond, ir.Atom) or (
        isinstance(cond, ir.Not) and isinstance(cond.item, ir.Atom)
    )


@by_identity(64)
def gates_of(ops: Sequence[Any]) -> Gates:
    """The gates of ``ops`` (each with a ``precondition``), built once per sequence."""
    needs = tuple(gate(op.precondition) for op in ops)
    counts: dict[str, int] = {}
    for pos, _ in needs:
        for atom in pos:
            counts[atom] = counts.get(atom, 0) + 1
    watch: dict[str, list[int]] = {}
    ungated: list[int] = []
    for i, (pos, _) in enumerate(needs):
        if not pos:
            ungated.append(i)
            continue  # the rarest atom: the fewest operators looked at for it
        rarest = min(pos, key=lambda a: (counts[a], a))
        watch.setdefault(rarest, []).append(i)
    rests = tuple(residual(op.precondition) for op in ops)
    return Gates(ops, needs, {a: tuple(v) for a, v in watch.items()}, tuple(ungated), rests)


def open_ops(ops: Sequence[Any], true: frozenset[str]) -> list[Any]:
    """``ops`` whose precondition's Boolean gate is open at atoms ``true``, in order."""
    return gates_of(ops).open(true)


def open_rests(ops: Sequence[Any], true: frozenset[str]) -> list[tuple[Any, ir.Condition | None]]:
    """:func:`open_ops`, each with what is left to read of its precondition."""
    return gates_of(ops).open_rests(true)
