"""Processes of equal preconditions merged: one activity per precondition, the same plans."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from smtplan_amao import ir
from smtplan_amao.backend_registry import make_backend
from smtplan_amao.encode_flows import act_symbol
from smtplan_amao.encode_happening import HappeningEncoder
from smtplan_amao.encode_merge import merge_processes
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task
from smtplan_amao.poly import Poly
from smtplan_amao.validate import validate

ROOT = Path(__file__).parent.parent
ON = ir.Atom("(on)")


def _process(name: str, pre: ir.Condition, fluent: str, effects=()) -> ir.GroundProcess:
    return ir.GroundProcess(name, pre, (ir.RateTerm(fluent, Poly.const(1)),), tuple(effects))


def _task(*processes: ir.GroundProcess) -> ir.Task:
    task = load_task(
        ROOT / "domains/nog-modified.pddl", ROOT / "instances/problems/modified/nog/n03-t1.pddl"
    )
    return replace(task, processes=processes)


def test_equal_preconditions_in_any_order_share_one_process() -> None:
    other = ir.Atom("(free)")
    merged = merge_processes(
        _task(
            _process("a", ir.And((ON, other)), "x"),
            _process("b", ON, "y"),
            _process("c", ir.And((other, ON)), "z"),
        )
    )
    assert [p.name for p in merged.processes] == ["a", "b"]
    assert [r.fluent for r in merged.processes[0].rates] == ["x", "z"]


def test_processes_with_boolean_effects_stay_apart() -> None:
    flag = ir.BoolEffect("(flag)", True)
    task = _task(_process("a", ON, "x", [flag]), _process("b", ON, "y"))
    assert merge_processes(task) is task


def test_a_rotation_is_one_process_per_joint_plane_and_direction() -> None:
    task = load_task(
        ROOT / "domains/nog-modified.pddl", ROOT / "instances/problems/modified/nog/n05-t1.pddl"
    )
    merged = merge_processes(task)
    # per link, plane and direction a move, and a propagate per link it affects
    assert len(task.processes) == 2 * 2 * (5 + 4 + 3 + 2 + 1)
    assert len(merged.processes) == 2 * 2 * 5
    moved = sorted(r.fluent for p in task.processes for r in p.rates)
    assert sorted(r.fluent for p in merged.processes for r in p.rates) == moved


@pytest.mark.parametrize(
    "domain, problem",
    [
        ("nog-modified", "modified/nog/n04-t2"),
        ("mcu-original", "original/mcu-1/n04-t1"),
        ("mcua-modified", "modified/mcua-0.5/n03-t1"),
    ],
)
def test_merged_and_separate_find_plans_at_the_same_least_bound(domain: str, problem: str) -> None:
    task = load_task(ROOT / f"domains/{domain}.pddl", ROOT / f"instances/problems/{problem}.pddl")
    bounds = []
    for merge in (True, False):
        outcome = plan_task(task, EncodingConfig(merge_processes=merge), bounds=range(8))
        assert outcome.status == "plan"
        assert validate(task, outcome.plan).valid
        bounds.append(outcome.bound)
    assert bounds[0] == bounds[1]


def test_a_process_kept_inactive_for_its_flow_is_not_merged() -> None:
    frozen = ROOT / "tests/fixtures/frozen"
    task = load_task(frozen / "drag-domain.pddl", frozen / "slow-problem.pddl")
    (drag,) = [p for p in task.processes if p.name == "(drag)"]
    brake = ir.GroundProcess("(brake)", drag.precondition, (ir.RateTerm("(d)", Poly.const(1)),))
    task = replace(task, processes=(brake, *task.processes))
    assert len(merge_processes(task).processes) == len(task.processes) - 1
    enc = HappeningEncoder(task, EncodingConfig(), make_backend("z3"))
    assert {"(brake)", "(drag)"} <= {p.name for p in enc.task.processes}
    assert enc.frozen == {act_symbol(drag)}
