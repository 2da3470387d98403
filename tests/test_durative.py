"""Durative actions: compiled into start action, process and end action; plans written
``t: (A args) [d]``; the validator checks durations and over-all conditions (on the open
interval), and the planner prints validated plans in that form."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao.cli import main
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import PlanStep, parse_plan, read_plan
from smtplan_amao.plan_durative import durative_names, fold, unfold
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES, assert_val_agrees

DUR = FIXTURES / "durative"


def _task(domain: str, problem: str):
    return load_task(DUR / f"{domain}-domain.pddl", DUR / f"{problem}-problem.pddl")


def test_compiled_operators_and_goal() -> None:
    task = _task("powerplant", "powerplant")
    actions = {a.name for a in task.actions}
    assert {"(run-engine@start e1)", "(run-engine@end e1)", "(pour@start e1 c1)"} <= actions
    assert {p.name for p in task.processes} >= {"(run-engine@run e1)", "(pour@run e1 c2)"}
    assert durative_names(task) == {"run-engine", "pour"}
    assert task.init_values["(run-engine@clock e1)"] == 0


@pytest.mark.parametrize(
    ("domain", "problem", "plan", "kind"),
    [
        ("powerplant", "powerplant", "powerplant-valid", None),
        ("powerplant", "powerplant", "powerplant-dry", "goal"),  # over all broken at t = 10
        ("powerplant", "powerplant", "powerplant-short", "precondition"),  # not 20 s
        ("tap", "tap", "tap-valid", None),
        ("tap", "tap", "tap-long", "precondition"),  # longer than the reserve at the start
        ("tap", "tap-drain", "tap-drain-valid", None),  # level 0 exactly at the end: fine
        ("tap", "tap-drain", "tap-drain-late", "goal"),  # level 0 inside the drain
        # a variable duration that ends as the level reaches 0: held on the open interval
        ("tap", "tap-empty", "tap-empty-valid", None),
        # the refill starts as the level touches 0, so it never goes below (the invariant
        # is judged with the motion after the start, as VAL does)
        ("fuel", "fuel", "fuel-touch-valid", None),
        ("fuel", "fuel", "fuel-late", "goal"),  # the level below 0 on (10, 10.5)
        ("fuel", "fuel", "fuel-early", "goal"),  # the refill reaches the rim at 19 < 19.5
    ],
)
def test_known_plans(domain: str, problem: str, plan: str, kind: str | None) -> None:
    report = validate(_task(domain, problem), read_plan(DUR / f"{plan}.plan"))
    if kind is None:
        assert report.valid, report.describe()
    else:
        assert not report.valid and report.failure.kind == kind, report.describe()


def test_fold_and_unfold_are_inverse() -> None:
    task = _task("powerplant", "powerplant")
    plan = read_plan(DUR / "powerplant-valid.plan")
    compiled = unfold(plan, durative_names(task))
    assert [s.action for s in compiled.steps][:2] == ["(pour@start e1 c2)", "(pour@end e1 c2)"]
    back = fold(compiled)
    assert [(s.time, s.action, s.duration) for s in back.steps] == [
        (s.time, s.action, s.duration) for s in plan.steps
    ]


def test_a_durative_step_needs_its_duration() -> None:
    task = _task("powerplant", "powerplant")
    plan = parse_plan("0: (run-engine e1)\n; end 20\n")
    plan.steps[0] = PlanStep(plan.steps[0].time, plan.steps[0].action, None)
    with pytest.raises(InputError, match="without a duration"):
        unfold(plan, durative_names(task))


def test_a_durative_step_without_its_duration_is_named_by_its_line() -> None:
    task = _task("powerplant", "powerplant")
    plan = parse_plan("; a plan\n0: (run-engine e1)\n; end 20\n", source="p.plan")
    with pytest.raises(InputError) as info:
        unfold(plan, durative_names(task))
    assert str(info.value).startswith("p.plan:2:1: error: durative action (run-engine e1)")


@pytest.mark.parametrize(
    ("domain", "problem"),
    [("powerplant", "powerplant"), ("tap", "tap-drain"), ("tap", "tap-empty"), ("fuel", "fuel")],
)
def test_planner_plans_validate_in_pddl21_form(domain: str, problem: str) -> None:
    task = _task(domain, problem)
    out = plan_task(task, EncodingConfig(), bounds=range(0, 8))
    assert out.status == "plan" and out.report is not None and out.report.valid
    folded = fold(out.plan)
    assert all("@" not in s.action for s in folded.steps)
    assert validate(task, folded).valid  # the printed form validates as well


def test_cli_prints_durations(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plan_file = tmp_path / "p.plan"
    args = ["plan", str(DUR / "powerplant-domain.pddl"), str(DUR / "powerplant-problem.pddl")]
    assert main([*args, "--plan-file", str(plan_file)]) == 0
    out = capsys.readouterr().out
    assert "(run-engine e1) [20.000]" in out and "@" not in out
    domain, problem = args[1], args[2]
    assert main(["validate", domain, problem, str(plan_file)]) == 0


@pytest.mark.parametrize(
    ("problem", "plan"),
    [
        ("powerplant", "powerplant-valid"),
        ("powerplant", "powerplant-dry"),
        ("powerplant", "powerplant-short"),
        ("tap", "tap-valid"),
        ("tap", "tap-long"),
        ("tap-drain", "tap-drain-valid"),
        ("tap-drain", "tap-drain-late"),
        ("tap-empty", "tap-empty-valid"),
        ("fuel", "fuel-touch-valid"),
        ("fuel", "fuel-late"),
        ("fuel", "fuel-early"),
    ],
)
def test_val_agrees_on_the_known_plans(problem: str, plan: str) -> None:
    domain = problem if problem in ("powerplant", "fuel") else "tap"
    paths = (DUR / f"{domain}-domain.pddl", DUR / f"{problem}-problem.pddl")
    assert_val_agrees(*paths, DUR / f"{plan}.plan")


def test_separated_preset_keeps_dependent_steps_apart() -> None:
    """The default lets the drain start at the instant the tap's end gives ``filled``
    (our happenings apply in order); ``separated`` keeps every two steps 0.01 apart, as
    PDDL 2.1's epsilon separation of mutex happenings wants (VAL's default tolerance)."""
    from smtplan_amao.encoding_config import get_preset

    task = _task("tap", "tap-drain")
    config = get_preset("separated")
    assert config.separation == Fraction(1, 100)
    out = plan_task(task, config, bounds=range(0, 8))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert out.plan.separated(Fraction(1, 100))
    times = sorted(s.time for s in out.plan.steps)
    assert len(set(times)) == len(times)
    assert validate(task, fold(out.plan)).valid


def test_separated_plans_are_valid_for_val(tmp_path: Path) -> None:
    from smtplan_amao.encoding_config import get_preset
    from smtplan_amao.val import ValUnavailable, validate_with_val

    paths = (DUR / "tap-domain.pddl", DUR / "tap-drain-problem.pddl")
    out = plan_task(load_task(*paths), get_preset("separated"), bounds=range(0, 8))
    assert out.status == "plan"
    try:
        verdict = validate_with_val(*paths, fold(out.plan))
    except ValUnavailable as exc:
        pytest.skip(f"VAL not available: {exc}")
    assert verdict.verdict == "valid", verdict.output


def test_min_separation_needs_one_action_per_happening() -> None:
    with pytest.raises(InputError, match="one action per happening"):
        EncodingConfig(min_separation="0.01")
    with pytest.raises(InputError, match="not a number"):
        EncodingConfig(actions_per_happening=1, min_separation="soon")
    with pytest.raises(InputError, match="negative"):
        EncodingConfig(actions_per_happening=1, min_separation=-1)


def test_folding_keeps_an_end_given_only_by_the_last_end_step() -> None:
    # a plan whose end is its last step (no end of its own) ends where that step was,
    # also once the step is folded into its start: the end printed was 0 before
    snaps = parse_plan(
        "0: (pour@start e1 c1)\n0: (run-engine@start e1)\n4: (pour@end e1 c1)\n"
        "20: (run-engine@end e1)\n"
    )
    assert snaps.end_time is None
    folded = fold(snaps)
    assert folded.end() == Fraction(20) and [s.time for s in folded.steps] == [0, 0]
