"""Processes with the same precondition merged into one (their rates added).

Processes whose ground preconditions are the same conjunction are active on exactly the
same intervals: the validator settles each from its own precondition, and equal
preconditions settle alike, round by round. One process with all their rates moves the
fluents as they do together. In the encoding that is one activity per precondition
instead of one per process: the AMAO rotation of a joint is a ``move`` process and one
``propagate`` process per downstream link, all guarded by the same atom; merged, every
angle the rotation moves reads the same guarded term ``ite(act, rate * d, 0)`` (one
column of the solver's simplex, shared by all of them, instead of one per process).

Only processes without Boolean effects are merged (effects of processes are applied by
the cascades per process), and not those kept inactive for a flow without a polynomial
closed form (named in the answer as they are written). The plan is still validated on
the task as written.
"""

from __future__ import annotations

from dataclasses import replace

from . import ir
from .simplify import conjuncts


def precondition_key(cond: ir.Condition) -> frozenset[ir.Condition]:
    """The conjuncts of a precondition, in any order."""
    return frozenset(conjuncts(cond))


def merge_processes(task: ir.Task, apart: frozenset[str] = frozenset()) -> ir.Task:
    """``task`` with the effect-free processes of equal preconditions merged, except those
    named in ``apart``; a merged process keeps the name and place of the first of its
    class."""
    keys = {id(p): precondition_key(p.precondition) for p in task.processes}
    classes: dict[frozenset[ir.Condition], list[ir.GroundProcess]] = {}
    for proc in task.processes:
        if _mergeable(proc, apart):
            classes.setdefault(keys[id(proc)], []).append(proc)
    if all(len(members) == 1 for members in classes.values()):
        return task
    merged: list[ir.GroundProcess] = []
    for proc in task.processes:
        if not _mergeable(proc, apart):
            merged.append(proc)
            continue
        members = classes[keys[id(proc)]]
        if members[0] is proc:
            rates = tuple(r for member in members for r in member.rates)
            merged.append(replace(proc, rates=rates))
    return replace(task, processes=tuple(merged))


def _mergeable(proc: ir.GroundProcess, apart: frozenset[str]) -> bool:
    return not proc.effects and proc.name not in apart
