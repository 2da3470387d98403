"""Interning the ground task: equal polynomials and comparisons become one object, and
the task keeps its value."""

from __future__ import annotations

from pathlib import Path

from smtplan_amao import ir
from smtplan_amao.constants import fold_constants
from smtplan_amao.evaluate import compares_in
from smtplan_amao.instantiate import instantiate
from smtplan_amao.intern import intern_task
from smtplan_amao.pipeline import load_task, parse_files
from smtplan_amao.read_common import Context

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = ROOT / "domains" / "mcu-modified.pddl"
PROBLEM = ROOT / "instances" / "problems" / "modified" / "mcu-0.5" / "n03-t1.pddl"


def _ground() -> ir.Task:
    domain, problem, ctx = parse_files(DOMAIN, PROBLEM)
    return fold_constants(instantiate(domain, problem, Context(("grounding",), ctx.warnings)))


def test_the_interned_task_has_the_same_value() -> None:
    task = _ground()
    assert intern_task(task) == task
    assert load_task(DOMAIN, PROBLEM) == task


def test_equal_comparisons_are_one_object() -> None:
    def by_value(task: ir.Task) -> dict[ir.Compare, set[int]]:
        out: dict[ir.Compare, set[int]] = {}
        for op in (*task.processes, *task.events, *task.actions):
            for cmp in compares_in(op.precondition):
                out.setdefault(cmp, set()).add(id(cmp))
        return out

    ground, interned = _ground(), load_task(DOMAIN, PROBLEM)
    assert any(len(ids) > 1 for ids in by_value(ground).values())  # grounding builds apart
    assert all(len(ids) == 1 for ids in by_value(interned).values())
    rates = [r.rate for p in interned.processes for r in p.rates]
    assert len({id(r) for r in rates}) == len(set(rates))
