"""Goals that no settled state satisfies: a wrap fluent compared beyond [lo, hi] is "no
plan" at once (exit 10, with the reason), and nothing else is."""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.cli import main
from smtplan_amao.errors import ExitCode
from smtplan_amao.goal_reach import unreachable_goal
from smtplan_amao.pipeline import load_task

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = ROOT / "domains/nog-modified.pddl"
PROBLEM = (Path(__file__).parent / "fixtures/planner/wrap-nog-modified-up.pddl").read_text()
GOAL = "(:goal (and (>= (angle l1 h) 10) (<= (angle l1 h) 20)))"


def _problem(tmp_path: Path, goal: str, init_change: tuple[str, str] = ("", "")) -> Path:
    text = PROBLEM.replace(GOAL, f"(:goal (and (>= (angle l1 h) 10) {goal}))")
    text = text.replace(*init_change) if init_change[0] else text
    path = tmp_path / "p.pddl"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("goal", "unreachable"),
    [
        ("(> (angle l2 v) 360)", True),  # the upward wrap fires above 360
        ("(>= (angle l2 v) 360)", False),  # 360 itself is a settled value
        ("(< (angle l2 v) 0)", True),
        ("(<= (angle l2 v) 0)", False),
        ("(= (angle l2 v) 400)", True),
        ("(= (angle l2 v) 200)", False),
        ("(< (- 300 (angle l2 v)) -70)", True),  # a falling expression: angle above 370
        ("(> (- 300 (angle l2 v)) -70)", False),
        ("(> (+ (angle l2 v) (angle l3 v)) 800)", False),  # two fluents: not this check's
    ],
)
def test_comparisons_beyond_the_range(tmp_path: Path, goal: str, unreachable: bool) -> None:
    task = load_task(DOMAIN, _problem(tmp_path, goal))
    assert (unreachable_goal(task, 6) is not None) == unreachable


def test_the_cli_answers_no_plan_with_the_reason(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    problem = _problem(tmp_path, "(> (angle l2 v) 360)")
    assert main(["plan", str(DOMAIN), str(problem)]) == ExitCode.NO_PLAN_IN_BOUND
    err = capsys.readouterr().err
    assert "no plan: the goal's (> (angle l2 v) 360) cannot hold" in err
    assert "stays within [0, 360]" in err


def test_a_token_that_starts_flipped_is_no_proof(tmp_path: Path) -> None:
    """The argument starts from ready tokens; with (wrap-ready l2 v) false at the start
    the check claims nothing (conservative: the reset would fire at once)."""
    problem = _problem(tmp_path, "(> (angle l2 v) 360)", (" (wrap-ready l2 v)", ""))
    assert unreachable_goal(load_task(DOMAIN, problem), 6) is None


def test_without_a_reset_event_there_is_no_proof(tmp_path: Path) -> None:
    text = DOMAIN.read_text()
    start = text.index("  (:event wrap-reset")
    end = text.index("(:process", start) if "(:process" in text[start:] else len(text) - 2
    domain = tmp_path / "d.pddl"
    domain.write_text(text[:start] + text[end:])
    task = load_task(domain, _problem(tmp_path, "(> (angle l2 v) 360)"))
    assert unreachable_goal(task, 6) is None
