"""The six AMAO domains: they parse, and their dynamics behave as domains/README.md says."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao.amao_problem import (
    FORMULATIONS,
    LEVELS,
    BaseTask,
    Goal,
    Variant,
    domain_path,
    problem_text,
)
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep
from smtplan_amao.validate import simulate, validate

VARIANTS = {
    "nog": Variant("nog"),
    "mcu": Variant("mcu", Fraction(1, 2)),
    "mcua": Variant("mcua", Fraction(1, 2)),
}


def _task(angles: dict[tuple[int, str], str], links: int = 3) -> BaseTask:
    init = {(i, p): Fraction(90 if p == "h" else 0) for i in range(1, links + 1) for p in "hv"}
    init.update({k: Fraction(v) for k, v in angles.items()})
    goal = Goal(1, "h", ">", Fraction(0))
    return BaseTask(links, 1, init, {}, (goal,))


def _load(tmp_path: Path, base: BaseTask, level: str, formulation: str):
    variant = VARIANTS[level]
    path = tmp_path / f"{level}-{formulation}.pddl"
    path.write_text(problem_text(base, variant, formulation))
    return load_task(domain_path(variant, formulation), path)


def _final(task, steps: list[tuple[str, str]], end: str) -> dict:
    plan = Plan([PlanStep(Fraction(t), a) for t, a in steps], end_time=Fraction(end))
    report = simulate(task, plan)
    assert report.valid, report.describe()
    return report.final_state.values


@pytest.mark.parametrize("level", LEVELS)
@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_domain_parses_and_grounds(tmp_path: Path, level: str, formulation: str) -> None:
    task = _load(tmp_path, _task({}), level, formulation)
    assert task.domain_name == f"amao-{level}-{formulation}"
    names = {a.name for a in task.actions}
    assert "(start-increase l2 l1 v)" in names and "(stop-decrease l3 l2 h)" in names
    assert any(p.name == "(propagate-increase l2 l1 h)" for p in task.processes)
    has_gravity = any(p.name.startswith("(gravity-") for p in task.processes)
    assert has_gravity == (level != "nog")


@pytest.mark.parametrize("level", LEVELS)
def test_gravity_alone_moves_a_free_link(tmp_path: Path, level: str) -> None:
    base = _task({(3, "v"): "200", (2, "v"): "250", (1, "v"): "300"})
    for formulation in FORMULATIONS:
        values = _final(_load(tmp_path, base, level, formulation), [], "2")
        moved = [values[f"(angle l{i} v)"] != base.init[i, "v"] for i in (1, 2, 3)]
        assert moved == ([False] * 3 if level == "nog" else [True] * 3)
        if level != "nog":  # l3 is moved by nothing but its own gravity, up toward 360
            assert values["(angle l3 v)"] > 200
        assert all(values[f"(angle l{i} h)"] == 90 for i in (1, 2, 3))


def test_mcu_gravity_rate_and_rest(tmp_path: Path) -> None:
    base = _task({(3, "v"): "359", (2, "v"): "0", (1, "v"): "360"})
    values = _final(_load(tmp_path, base, "mcu", "modified"), [], "10")
    assert values["(angle l3 v)"] == 360  # reaches rest after 2 s at 0.5 deg/s, stays
    assert values["(angle l2 v)"] == 0 and values["(angle l1 v)"] == 360  # at rest: not pushed


def test_mcua_speed_resets_when_grasped(tmp_path: Path) -> None:
    base = _task({(1, "v"): "300"})
    task = _load(tmp_path, base, "mcua", "modified")
    values = _final(task, [("4", "(start-increase l2 l1 h)")], "4")
    assert values["(gspeed l1)"] == 0
    assert values["(angle l1 v)"] == 300 + Fraction(1, 2) * Fraction(1, 2) * 16  # a t^2 / 2


@pytest.mark.parametrize("level", LEVELS)
@pytest.mark.parametrize(
    ("start", "way", "end"),
    [
        ("359.5", "increase", "0.5"),
        ("0.5", "decrease", "359.5"),
        ("360", "increase", "1"),
        ("0", "decrease", "359"),
    ],
)
def test_wrap_keeps_orientation(tmp_path: Path, level: str, start: str, way: str, end: str) -> None:
    """Turning by 1 degree across 0/360 lands 1 degree further, on the other side."""
    base = _task({(1, "h"): start, (2, "h"): "90"})
    steps = [("0", f"(start-{way} l2 l1 h)"), ("0.05", f"(stop-{way} l2 l1 h)")]
    for formulation in FORMULATIONS:
        values = _final(_load(tmp_path, base, level, formulation), steps, "1")
        assert values["(angle l1 h)"] == Fraction(end)
        assert values["(angle l2 h)"] == 90  # held still


@pytest.mark.parametrize("level", ["mcu", "mcua"])
def test_vertical_wrap_from_rest_under_gravity(tmp_path: Path, level: str) -> None:
    """From rest at 0, a small decrease crosses to 360 - d; gravity then returns it to 360."""
    base = _task({(1, "v"): "0", (2, "v"): "0", (3, "v"): "0"})
    steps = [("0", "(start-decrease l2 l1 v)"), ("0.05", "(stop-decrease l2 l1 v)")]
    finals = []
    for formulation in FORMULATIONS:
        task = _load(tmp_path, base, level, formulation)
        assert _final(task, steps, "0.05")["(angle l1 v)"] == 359
        finals.append(_final(task, steps, "100"))
        assert finals[-1]["(angle l1 v)"] == 360
    assert finals[0]["(angle l1 v)"] == finals[1]["(angle l1 v)"]


def test_one_manipulation_at_a_time(tmp_path: Path) -> None:
    task = _load(tmp_path, _task({}), "nog", "original")
    plan = Plan(
        [
            PlanStep(Fraction(0), "(start-increase l2 l1 h)"),
            PlanStep(Fraction(1), "(start-increase l3 l2 v)"),
        ]
    )
    report = validate(task, plan)
    assert not report.valid and "in-use" in report.describe()


def test_propagation_moves_affected_links_only(tmp_path: Path) -> None:
    base = _task({}, links=4)
    steps = [("0", "(start-increase l3 l2 h)"), ("1", "(stop-increase l3 l2 h)")]
    values = _final(_load(tmp_path, base, "nog", "modified"), steps, "1")
    assert [values[f"(angle l{i} h)"] for i in (1, 2, 3, 4)] == [110, 110, 90, 90]
