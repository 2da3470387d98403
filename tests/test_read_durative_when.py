"""Conditional effects of durative actions: same-time ``when`` on a snap action, and an
at-end effect under an at-start condition remembered by a fresh atom."""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.cli import main
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.plan_durative import fold
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES, assert_val_agrees

DUR = FIXTURES / "durative"
OVEN = (DUR / "oven-domain.pddl", DUR / "oven-problem.pddl")


@pytest.mark.parametrize(
    ("plan", "missing"),
    [
        ("oven-valid", None),
        ("oven-hot-too-late", "(baked a)"),  # hot at the end, not at the start
        ("oven-no-fan", "(burnt a)"),  # burnt at the start, not saved at the end
        ("oven-shake-early", "(shaken a)"),  # not baked when the shake started
    ],
)
def test_known_plans(plan: str, missing: str | None) -> None:
    report = validate(load_task(*OVEN), read_plan(DUR / f"{plan}.plan"))
    if missing is None:
        assert report.valid, report.describe()
    else:
        assert not report.valid and report.failure.kind == "goal", report.describe()
        assert missing in report.describe()


def test_the_start_remembers_its_condition_for_the_end() -> None:
    task = load_task(*OVEN)
    assert "(bake@when0 a)" in task.atoms
    start = next(a for a in task.actions if a.name == "(bake@start a)")
    end = next(a for a in task.actions if a.name == "(bake@end a)")
    assert "(bake@when0 a)" in str(start.effects)
    assert "(bake@when0 a)" in str(end.effects)  # read and cleared


def test_planner_plans_validate() -> None:
    task = load_task(*OVEN)
    out = plan_task(task, EncodingConfig(), bounds=range(0, 8))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert validate(task, fold(out.plan)).valid


@pytest.mark.parametrize("plan", ["oven-hot-too-late", "oven-no-fan"])
def test_val_agrees(plan: str) -> None:
    """VAL judges the valid plan invalid: its forall over a conditional effect of a
    durative action adds ``(shaken b)`` for a tray not baked at the shake's start
    (results/val-disagreements.md), so only the plans without that difference."""
    assert_val_agrees(*OVEN, DUR / f"{plan}.plan")


@pytest.mark.parametrize(
    ("effect", "code", "message"),
    [
        ("(when (over all (p)) (at end (q)))", 34, "an over-all condition of a conditional"),
        ("(when (at end (p)) (at start (q)))", 30, "cannot depend on an at-end condition"),
        ("(when (at start (p)) (increase (x) (* #t 1)))", 34, "continuous effect inside"),
        ("(when (at start (p)) (q))", 30, "expected (at start e) or (at end e)"),
        ("(when (at start (p)))", 30, "expected (when <timed condition> <timed effect>)"),
    ],
)
def test_bad_conditional_effects(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], effect: str, code: int, message: str
) -> None:
    domain = tmp_path / "d.pddl"
    domain.write_text(
        "(define (domain d) (:requirements :durative-actions :fluents)\n"
        " (:predicates (p) (q)) (:functions (x))\n"
        " (:durative-action a :parameters () :duration (= ?duration 1)\n"
        f"  :effect {effect}))\n"
    )
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem p) (:domain d) (:init (= (x) 0)) (:goal (q)))")
    assert main(["plan", str(domain), str(problem)]) == code
    err = capsys.readouterr().err
    assert message in err and f"{domain}:4:" in err and "Traceback" not in err
