"""ENHSP: the parser on recorded outputs of both jars, and live runs with Java."""

from __future__ import annotations

import shutil
from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao.enhsp import (
    CONFIGS,
    JARS,
    EnhspUnavailable,
    config_args,
    find_jar,
    parse_output,
    run_enhsp,
)
from smtplan_amao.pipeline import load_task
from smtplan_amao.validate import validate

HERE = Path(__file__).parent / "fixtures" / "enhsp"
RECORDED = HERE / "recorded"
BOTH = sorted(JARS)


def recorded(jar: str, case: str) -> tuple[str, str | None, int]:
    text = (RECORDED / f"{jar}-{case}.txt").read_text()
    header, _, body = text.partition("\n")
    plan = RECORDED / f"{jar}-{case}.plan"
    code = int(header.split()[1].removeprefix("rc="))
    return body, plan.read_text() if plan.is_file() else None, code


def parse(jar: str, case: str):
    body, plan, code = recorded(jar, case)
    return parse_output(body, plan, code)


@pytest.mark.parametrize("jar", BOTH)
def test_tank_plan_and_figures(jar: str) -> None:
    result = parse(jar, "tank")
    assert result.status == "solved"
    assert [(s.time, s.action) for s in result.plan.steps] == [
        (0, "(open-valve)"),
        (4, "(close-valve)"),
    ]
    assert result.end_time == 4 and result.figures.plan_end_claimed == 4
    assert result.figures.expanded_nodes == 7 and result.figures.plan_length == 6
    assert result.figures.planning_time_ms is not None


@pytest.mark.parametrize("jar", BOTH)
def test_waiting_brackets_are_absolute_end_times(jar: str) -> None:
    # "7.0: -----waiting---- [8.0]" is followed by a step at 8.0: [T] is an end, not a duration
    result = parse(jar, "rotor2")
    assert [s.time for s in result.plan.steps] == [0, 7, 8, 12]
    assert result.end_time == 12


def test_printed_end_time_wrong_in_015() -> None:
    result = parse("enhsp-0.15", "rotor3-dp05")
    assert result.status == "solved"
    assert result.figures.elapsed_time == Fraction(1, 2)
    assert result.figures.plan_end_claimed == Fraction(1, 2)  # before the last step
    assert result.end_time == Fraction(15, 2)  # the real end, from the printed steps


def test_wrong_015_plan_is_rejected_and_010_plan_valid() -> None:
    task = load_task(HERE / "rotor-domain.pddl", HERE / "rotor3-problem.pddl")
    assert not validate(task, parse("enhsp-0.15", "rotor3-dp05").plan).valid
    assert validate(task, parse("enhsp-0.10", "rotor3-dp05").plan).valid


def test_015_last_wait_printed_short_end_from_the_search_metric() -> None:
    """0.15 prints the last wait as ending at 3.0, where its last step is; its search
    cost (16: 3 actions and 13 time steps of 1.0) says the plan ends at 13, and there the
    goal holds (at 3.0 it does not)."""
    result = parse("enhsp-0.15", "mcu-n08-t2")
    assert result.figures.delta_planning == 1 and result.figures.metric == 16
    assert result.figures.end_from_metric and result.end_time == 13
    root = HERE.parent.parent.parent
    task = load_task(
        root / "domains/mcu-modified.pddl", root / "instances/problems/modified/mcu-0.5/n08-t2.pddl"
    )
    assert validate(task, result.plan).valid
    short = parse_output(*recorded("enhsp-0.15", "mcu-n08-t2")[:2], 0, False, time_metric=False)
    assert short.end_time == 3 and not validate(task, short.plan).valid


@pytest.mark.parametrize(("jar", "case"), [(j, c) for j in BOTH for c in ("rotor2", "rotor3-dp05")])
def test_the_search_metric_agrees_with_printed_waits_that_are_right(jar: str, case: str) -> None:
    result = parse(jar, case)
    figures = result.figures
    assert not figures.end_from_metric
    searched = (round(figures.metric) - len(result.plan.steps)) * figures.delta_planning
    assert searched == result.end_time  # the cost formula gives the printed end exactly


@pytest.mark.parametrize("jar", BOTH)
def test_exception_with_exit_code_zero_is_a_crash(jar: str) -> None:
    body, _plan, code = recorded(jar, "tank-hlm-exception")
    assert code == 0
    result = parse_output(body, None, code)
    assert result.status == "crashed" and result.plan is None
    assert "UnsupportedOperationException: Only And Condition supported" in result.message


def test_exception_then_unsolvable_claim_is_a_crash() -> None:
    body, _plan, code = recorded("enhsp-0.15", "tank-fd-exception")
    assert code == 0 and "Unsolvable Problem" in body
    assert parse_output(body, None, code).status == "crashed"


@pytest.mark.parametrize("jar", BOTH)
def test_unsolvable_and_syntax_error(jar: str) -> None:
    assert parse(jar, "tank-unsolvable").status == "unsolvable"
    error = parse(jar, "tank-syntax-error")
    assert error.status == "error" and "mismatched input ':condition'" in error.message


def test_timeout_memout_and_silence() -> None:
    assert parse_output("Grounding..\n", None, -9, timed_out=True).status == "timeout"
    oom = "Terminating due to java.lang.OutOfMemoryError: Java heap space\n"
    assert parse_output(oom, None, 3).status == "memout"
    assert parse_output("Domain parsed\n", None, 0).status == "error"
    assert parse_output("Domain parsed\n", None, -11).status == "crashed"


def test_configurations() -> None:
    assert config_args("sat-hmrp") == ["-planner", "sat-hmrp"]
    assert config_args("default") == []
    assert config_args("args:-h hadd -s gbfs") == ["-h", "hadd", "-s", "gbfs"]
    assert "opt-blind" in CONFIGS
    with pytest.raises(ValueError, match="unknown ENHSP configuration"):
        config_args("fastest")


def test_unknown_jar_path() -> None:
    with pytest.raises(EnhspUnavailable, match="no ENHSP jar"):
        find_jar("/nonexistent/enhsp.jar")


# -- live runs --------------------------------------------------------------------
def live_jar(name: str) -> str:
    if shutil.which("java") is None:
        pytest.skip("Java is not installed (ENHSP runs with `java -jar`)")
    try:
        find_jar(name)
    except EnhspUnavailable as exc:
        pytest.skip(str(exc))
    return name


@pytest.mark.parametrize("jar", BOTH)
def test_live_tank_plan_validates(jar: str, tmp_path: Path) -> None:
    result = run_enhsp(
        HERE / "tank-domain.pddl", HERE / "tank-problem.pddl", live_jar(jar), timeout=30,
        memory_mb=512, workdir=tmp_path,
    )  # fmt: skip
    assert result.status == "solved", result.message
    assert result.raw_output.is_file() and result.wall_time > 0
    task = load_task(HERE / "tank-domain.pddl", HERE / "tank-problem.pddl")
    assert validate(task, result.plan).valid


@pytest.mark.parametrize("jar", BOTH)
def test_live_exception_detected(jar: str, tmp_path: Path) -> None:
    result = run_enhsp(
        HERE / "tank-domain.pddl", HERE / "tank-problem.pddl", live_jar(jar), "opt-hlm",
        timeout=30, memory_mb=512, workdir=tmp_path,
    )  # fmt: skip
    assert result.returncode == 0 and result.status == "crashed"


def test_live_timeout(tmp_path: Path) -> None:
    result = run_enhsp(
        HERE / "rotor-domain.pddl", HERE / "rotor3-problem.pddl", live_jar("enhsp-0.15"),
        timeout=0.2, memory_mb=512, workdir=tmp_path,
    )  # fmt: skip
    assert result.status == "timeout" and result.wall_time < 5
