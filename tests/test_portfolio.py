"""The portfolio (``--encoding A,B``): one process per preset, the first plan wins, and
every other ending keeps its documented exit code."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from smtplan_amao import portfolio
from smtplan_amao.cli import main
from smtplan_amao.encoding_config import EncodingConfig, get_preset
from smtplan_amao.errors import ExitCode, InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import Outcome
from smtplan_amao.validate import validate

ROOT = Path(__file__).resolve().parent.parent
DOMAIN = str(ROOT / "domains/nog-modified.pddl")
PROBLEM = str(Path(__file__).parent / "fixtures/planner/wrap-nog-modified-up.pddl")
PAIR = "default,wrap-in-interval"


def test_the_portfolio_prints_a_plan_the_validator_accepts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan_file = tmp_path / "p.plan"
    args = ["plan", DOMAIN, PROBLEM, "--encoding", PAIR, "--format", "json"]
    code = main([*args, "--plan-file", str(plan_file)])
    data = json.loads(capsys.readouterr().out)
    assert code == ExitCode.OK and data["status"] == "plan"
    assert data["encoding"] in PAIR.split(",")
    task = load_task(DOMAIN, PROBLEM)
    assert validate(task, read_plan(plan_file)).valid


def test_more_presets_than_cores_is_an_input_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(portfolio, "available_cores", lambda: 1)
    assert main(["plan", DOMAIN, PROBLEM, "--encoding", PAIR]) == ExitCode.INPUT_ERROR
    assert "at most one per core" in capsys.readouterr().err


def _configs() -> list[EncodingConfig]:
    return [get_preset("default"), get_preset("wrap-in-interval")]


@pytest.fixture
def two_cores(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(portfolio, "available_cores", lambda: 2)


@pytest.mark.usefixtures("two_cores")
def test_the_first_plan_wins_and_the_slow_member_is_stopped() -> None:
    def run(config: EncodingConfig) -> Outcome:
        if config.name == "default":
            import time

            time.sleep(60)  # killed long before this ends
        return Outcome("plan", bound=1)

    name, out = portfolio.plan_portfolio(_configs(), run)
    assert (name, out.status) == ("wrap-in-interval", "plan")


@pytest.mark.usefixtures("two_cores")
def test_without_a_plan_the_most_telling_answer_decides() -> None:
    def run(config: EncodingConfig) -> Outcome:
        return Outcome("out-of-time" if config.name == "default" else "no-plan-in-bound")

    assert portfolio.plan_portfolio(_configs(), run)[1].status == "no-plan-in-bound"


@pytest.mark.usefixtures("two_cores")
def test_a_member_error_keeps_its_exit_code() -> None:
    def run(config: EncodingConfig) -> Outcome:
        raise InputError("bad input", found="x")

    with pytest.raises(portfolio.MemberFailed, match="bad input") as info:
        portfolio.plan_portfolio(_configs(), run)
    assert info.value.exit_code == ExitCode.INPUT_ERROR


@pytest.mark.usefixtures("two_cores")
def test_a_member_that_dies_is_an_internal_error() -> None:
    def run(config: EncodingConfig) -> Outcome:
        os._exit(3)

    with pytest.raises(portfolio.MemberFailed, match="died") as info:
        portfolio.plan_portfolio(_configs(), run)
    assert info.value.exit_code == ExitCode.INTERNAL_ERROR


def _shares() -> list[EncodingConfig]:
    return [get_preset("bounds-even"), get_preset("bounds-odd")]


def _no_plan(*bounds: int) -> Outcome:
    from smtplan_amao.deepen import BoundRecord

    return Outcome("no-plan-in-bound", records=[BoundRecord(b, "unsat", 0, 0) for b in bounds])


@pytest.mark.usefixtures("two_cores")
def test_no_plan_from_one_share_of_the_bounds_is_not_no_plan() -> None:
    def run(config: EncodingConfig) -> Outcome:
        return _no_plan(1, 3) if config.bound_offset else Outcome("out-of-time")

    assert portfolio.plan_portfolio(_shares(), run)[1].status == "out-of-time"


@pytest.mark.usefixtures("two_cores")
def test_no_plan_from_every_share_is_no_plan_at_every_bound() -> None:
    def run(config: EncodingConfig) -> Outcome:
        return _no_plan(1, 3) if config.bound_offset else _no_plan(0, 2)

    out = portfolio.plan_portfolio(_shares(), run)[1]
    assert out.status == "no-plan-in-bound"
    assert [r.bound for r in out.records] == [0, 1, 2, 3]


def test_a_share_checks_its_bounds_only() -> None:
    from smtplan_amao.planner import plan_task

    task = load_task(DOMAIN, PROBLEM)
    out = plan_task(task, get_preset("bounds-odd"), bounds=range(0, 8))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert [r.bound for r in out.records] == list(range(1, out.bound + 1, 2))


def test_a_share_needs_an_offset_below_its_stride() -> None:
    with pytest.raises(InputError, match="bound_offset"):
        EncodingConfig(bound_stride=2, bound_offset=2)


def test_the_two_shares_plan_together(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    if portfolio.available_cores() < 2:
        pytest.skip("a portfolio of two needs two cores")
    plan_file = tmp_path / "p.plan"
    args = ["plan", DOMAIN, PROBLEM, "--encoding", "bounds-even,bounds-odd"]
    assert main([*args, "--plan-file", str(plan_file)]) == ExitCode.OK
    assert validate(load_task(DOMAIN, PROBLEM), read_plan(plan_file)).valid


def test_no_plan_at_skipped_bounds_names_the_bounds_checked(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["plan", DOMAIN, PROBLEM, "--bound-max", "1", "--encoding", "bounds-even"]
    assert main(args) == ExitCode.NO_PLAN_IN_BOUND  # bound 0 only: the start is no goal
    assert "no plan at the bounds checked (0)" in capsys.readouterr().err


@pytest.mark.usefixtures("two_cores")
def test_a_member_stopped_by_the_cpu_limit_is_out_of_time() -> None:
    import signal

    def run(config: EncodingConfig) -> Outcome:
        os.kill(os.getpid(), signal.SIGXCPU)  # what RLIMIT_CPU sends
        return Outcome("plan")

    assert portfolio.plan_portfolio(_configs(), run)[1].status == "out-of-time"


def test_a_named_portfolio_on_too_few_cores_runs_its_first_members() -> None:
    assert portfolio.members_for("race", 2) == (["agenda-widen-hold", "agenda-seed-yices"], "")
    names, warning = portfolio.members_for("race", 1)
    assert names == ["agenda-widen-hold"]
    assert "1 core(s): portfolio race runs agenda-widen-hold of" in warning
    # a list written out by hand is the caller's: check_size refuses it on one core
    assert portfolio.members_for("agenda-widen,agenda-seed", 1)[0] == [
        "agenda-widen",
        "agenda-seed",
    ]


def test_plan_on_one_core_runs_the_race_s_first_member(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(portfolio, "available_cores", lambda: 1)
    code = main(["plan", DOMAIN, PROBLEM, "--format", "json"])
    captured = capsys.readouterr()
    assert code == ExitCode.OK and json.loads(captured.out)["status"] == "plan"
    assert "portfolio race runs agenda-widen" in captured.err


def test_the_cores_available_are_the_affinity_s_within_the_cgroup_quota(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setattr(os, "sched_getaffinity", lambda _pid: {0, 1, 2, 3})
    monkeypatch.setattr(portfolio, "CPU_MAX", tmp_path / "none")  # no quota readable
    assert portfolio.available_cores() == 4
    quota = tmp_path / "cpu.max"
    monkeypatch.setattr(portfolio, "CPU_MAX", quota)
    for text, cores in [("max 100000\n", 4), ("150000 100000\n", 1), ("50000 100000\n", 1)]:
        quota.write_text(text)  # (half a core is still one process)
        assert portfolio.available_cores() == cores, text
    quota.write_text("200000 100000\n")
    monkeypatch.setattr(os, "sched_getaffinity", lambda _pid: {3})
    assert portfolio.available_cores() == 1  # the affinity allows one


def _children(pid: int) -> list[int]:
    path = Path(f"/proc/{pid}/task/{pid}/children")
    try:
        return [int(p) for p in path.read_text().split()]
    except FileNotFoundError:
        return []


def _gone(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] == "Z"
    except FileNotFoundError:
        return True


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_the_members_die_with_a_planner_killed_outright() -> None:
    # a problem the race does not solve in seconds (unsolved by every run at 300 s)
    hard = [
        str(ROOT / "domains/mcua-original.pddl"),
        str(ROOT / "instances/problems/original/mcua-0.1/n12-t1.pddl"),
    ]
    args = [sys.executable, "-m", "smtplan_amao.cli", "plan", *hard, "--time-limit", "120"]
    planner = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    members: list[int] = []
    for _ in range(600):  # the members start after parsing and grounding
        members = _children(planner.pid)
        if len(members) >= 2 or planner.poll() is not None:
            break
        time.sleep(0.05)
    assert len(members) >= 2, "the race started no members"
    planner.send_signal(signal.SIGKILL)  # no atexit runs: only the kernel can stop them
    planner.wait()
    for _ in range(100):
        if all(_gone(pid) for pid in members):
            return
        time.sleep(0.05)
    for pid in members:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    pytest.fail("a portfolio member outlived the planner killed outright")
