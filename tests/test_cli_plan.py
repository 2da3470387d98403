"""``smtplan-amao plan``: output formats, files, and every exit code."""

from __future__ import annotations

import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao import decode as decode_module
from smtplan_amao.cli import main
from smtplan_amao.errors import ExitCode
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep, read_plan
from smtplan_amao.validate import validate

FIX = Path(__file__).parent / "fixtures" / "validator"
TANK = [str(FIX / "tank-domain.pddl"), str(FIX / "tank-problem.pddl")]
ANGLE = [str(FIX / "angle-domain.pddl"), str(FIX / "angle-problem.pddl")]

EXPONENTIAL = """(define (domain grow) (:requirements :fluents :time)
  (:predicates (on)) (:functions (x))
  (:action go :parameters () :precondition (not (on)) :effect (on))
  (:process grow :parameters () :precondition (on) :effect (increase (x) (* #t (x)))))"""
EXPONENTIAL_PROBLEM = """(define (problem g1) (:domain grow)
  (:init (= (x) 1)) (:goal (> (x) 5)))"""


def read_plan_text(data: dict) -> Plan:
    steps = [
        PlanStep(Fraction(h["time"]), a) for h in data["plan"]["happenings"] for a in h["actions"]
    ]
    return Plan(steps=steps, end_time=Fraction(data["plan"]["end_time"]))


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(["plan", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_plan_is_printed_and_validates(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plan_file = tmp_path / "tank.plan"
    code, out, _ = run([*TANK, "--plan-file", str(plan_file)], capsys)
    assert code == ExitCode.OK
    assert "(open)" in out and "; end" in out
    assert plan_file.read_text() == out
    assert validate(load_task(*TANK), read_plan(plan_file)).valid


def test_json_output(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run([*ANGLE, "--format", "json"], capsys)
    data = json.loads(out)
    assert code == ExitCode.OK
    assert data["status"] == "plan" and data["bound"] == 1  # the wrap inside the interval
    assert data["backend"] == "z3"  # neither --backend nor the preset names one
    assert [b["result"] for b in data["bounds"]] == ["unsat", "sat"]
    assert all(b["variables"] > 0 and b["assertions"] > 0 for b in data["bounds"])
    assert data["makespan"] == data["plan"]["end_time"]
    # the events the validator fired for this plan, at their happenings (the wrap)
    fired = [(h["time"], h["events"]) for h in data["plan"]["happenings"] if h["events"]]
    plan = read_plan_text(data)
    report = validate(load_task(*ANGLE), plan)
    assert fired and fired == [
        (h["time"], h["events"]) for h in report.to_json()["happenings"] if h["events"]
    ]


def test_optimize_makespan(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run([*TANK, "--optimize", "makespan"], capsys)
    assert code == ExitCode.OK
    # level rises at 2 per second from 0; the goal needs level >= 8: end 4 is optimal
    assert "; end 4.000" in out
    assert "(optimal at bound 1, among plans of at most 2 happenings)" in out


def test_verbose_prints_phases_and_sizes(capsys: pytest.CaptureFixture[str]) -> None:
    # (the complete search: a portfolio's members print from their own processes)
    code, _, err = run([*TANK, "--encoding", "default", "-v"], capsys)
    assert code == ExitCode.OK
    assert "bound 0: unsat" in err and "variables" in err and "time solve" in err


def test_emit_smt2_is_deterministic(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    first, second = tmp_path / "a", tmp_path / "b"
    for target in (first, second):
        assert run([*ANGLE, "--emit-smt2", str(target)], capsys)[0] == ExitCode.OK
    names = sorted(p.name for p in first.iterdir())
    assert names == ["bound-000.smt2", "bound-001.smt2"]  # the wrap inside the interval
    for name in names:
        assert (first / name).read_text() == (second / name).read_text()
        assert "(check-sat)" in (first / name).read_text()


def test_no_plan_in_bound(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run([*ANGLE, "--encoding", "no-wrap", "--bound-max", "1"], capsys)
    assert code == ExitCode.NO_PLAN_IN_BOUND
    assert out == "" and "no plan with at most 1 happenings" in err


def test_out_of_time(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(
        [*ANGLE, "--bound-min", "60", "--bound-max", "60", "--time-limit", "0.01"], capsys
    )
    assert code == ExitCode.OUT_OF_TIME
    assert out == "" and "out of time" in err


def test_time_limit_holds_outside_the_solver(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A phase that does not watch the deadline (here a validator that never returns)
    still ends with the out-of-time exit shortly after the limit."""
    import time

    from smtplan_amao import decode

    def never(*args, **kwargs):
        while True:
            time.sleep(0.01)

    monkeypatch.setattr(decode, "validate", never)
    start = time.monotonic()
    code, out, err = run([*TANK, "--encoding", "default", "--time-limit", "0.5"], capsys)
    assert code == ExitCode.OUT_OF_TIME and out == ""
    assert "outside the solver" in err and time.monotonic() - start < 10
    # the race: its agendas' later searches see the deadline pass in their setup
    start = time.monotonic()
    code, out, err = run([*TANK, "--time-limit", "0.5"], capsys)
    assert code == ExitCode.OUT_OF_TIME and out == "" and time.monotonic() - start < 10


def test_input_errors(capsys: pytest.CaptureFixture[str]) -> None:
    assert run([*TANK, "--encoding", "no-such-preset"], capsys)[0] == ExitCode.INPUT_ERROR
    assert run([TANK[0], "missing.pddl"], capsys)[0] == ExitCode.INPUT_ERROR
    assert run([*TANK, "--bound-min", "3", "--bound-max", "2"], capsys)[0] == ExitCode.INPUT_ERROR


def test_unsupported_flow(write, capsys: pytest.CaptureFixture[str]) -> None:
    domain, problem = write("d.pddl", EXPONENTIAL), write("p.pddl", EXPONENTIAL_PROBLEM)
    code, _, err = run([str(domain), str(problem)], capsys)
    assert code == ExitCode.UNSUPPORTED and "not polynomial in time" in err


def test_rejected_plan_is_an_internal_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real = decode_module.validate

    def strict(task, plan, resume=None):  # the goal made unreachable: the validator says no
        from dataclasses import replace

        from smtplan_amao import ir

        return real(replace(task, goal=ir.FALSE), plan, resume=resume)

    monkeypatch.setattr(decode_module, "validate", strict)
    code, out, err = run(TANK, capsys)
    assert code == ExitCode.INTERNAL_ERROR
    assert out == "" and "validator rejects" in err


def test_out_of_memory() -> None:
    # subprocesses: the address-space cap must not hit the test process
    args = [*ANGLE, "--bound-min", "600", "--bound-max", "600"]
    for limit in ("60", "250"):  # below the start-up need; exhausted while encoding
        proc = subprocess.run(
            [sys.executable, "-m", "smtplan_amao.cli", "plan", *args, "--memory-limit", limit],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert proc.returncode == ExitCode.OUT_OF_MEMORY, proc.stderr
        assert "out of memory" in proc.stderr and proc.stdout == ""


def test_a_portfolio_s_members_share_the_memory_limit() -> None:
    # a subprocess: the cap must not hit the test process; 40 MB more than in use is
    # room for one process (32 MB at least) but not for two
    code = (
        "import resource, sys\n"
        "from smtplan_amao import cli_plan\n"
        "import z3\n"
        "limit = cli_plan._address_space_mb() + 40\n"
        "members = int(sys.argv[1])\n"
        "try:\n"
        "    cli_plan._limit_memory(limit, members)\n"
        "except MemoryError as exc:\n"
        "    print('refused', exc)\n"
        "else:\n"
        "    cap = resource.getrlimit(resource.RLIMIT_AS)[0] // 2**20\n"
        "    print('capped', limit - cap)\n"
    )
    outputs = [
        subprocess.run(
            [sys.executable, "-c", code, members], capture_output=True, text=True, timeout=60
        ).stdout
        for members in ("1", "2")
    ]
    assert outputs[0].startswith("capped ")  # one process: the whole limit
    assert int(outputs[0].split()[1]) <= 1  # (in use measured again: a MB or so)
    assert outputs[1].startswith("refused") and "(2 processes)" in outputs[1]


def test_list_encodings_needs_no_domain_or_problem(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["--list-encodings"], capsys)
    names = [line.split(":")[0] for line in out.splitlines()]
    assert code == 0 and names[0] == "default" and "no-wait" in names


ROOT = Path(__file__).resolve().parent.parent
MCU = [
    str(ROOT / "domains/mcu-modified.pddl"),
    str(ROOT / "instances/problems/modified/mcu-0.5/n03-t2.pddl"),
]


def test_without_an_encoding_the_race_plans(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan_file = tmp_path / "p.plan"
    code, out, _ = run([*MCU, "--format", "json", "--plan-file", str(plan_file)], capsys)
    data = json.loads(out)
    assert code == ExitCode.OK and data["encoding"] in ("agenda-widen-hold", "agenda-seed-yices")
    assert validate(load_task(*MCU), read_plan(plan_file)).valid


@pytest.mark.parametrize("option", [["--bound-max", "30"], ["--bound-min", "0"], ["--step", "1"]])
def test_a_bound_option_asks_for_the_complete_search(
    option: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    # the least bound is 1 here; the race's agendas join searches of more happenings
    code, out, _ = run([*MCU, *option, "--format", "json"], capsys)
    data = json.loads(out)
    assert code == ExitCode.OK and "encoding" not in data and data["bound"] == 1
    assert [b["result"] for b in data["bounds"]] == ["unsat", "sat"]


def test_the_race_prints_each_member_s_progress() -> None:
    # the members print from their own processes: seen on the real standard error
    args = [sys.executable, "-m", "smtplan_amao.cli", "plan", *MCU, "-v"]
    done = subprocess.run(args, capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == ExitCode.OK
    assert "[agenda-widen-hold] search 1, bound 0:" in done.stderr
    assert "portfolio: " in done.stderr and " answered" in done.stderr


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_CPU's SIGXCPU")
@pytest.mark.parametrize("encoding", ["agenda-widen", "race"])
def test_a_cpu_limit_is_the_searchs_time_limit(encoding: str) -> None:
    """Under ``ulimit -t`` (a benchmark's CPU limit) the planner shares out the CPU time
    it has and ends with the out-of-time exit, instead of being killed by SIGXCPU."""
    import resource

    root = Path(__file__).resolve().parent.parent
    hard = [  # unsolved by the race in 300 s: no plan within a few seconds
        str(root / "domains" / "mcua-original.pddl"),
        str(root / "instances" / "problems" / "original" / "mcua-0.1" / "n12-t1.pddl"),
    ]

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_CPU, (6, 20))

    cmd = [sys.executable, "-m", "smtplan_amao.cli", "plan", *hard, "--encoding", encoding]
    done = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=limit, timeout=60)
    assert done.returncode == ExitCode.OUT_OF_TIME, done.stderr[-500:]
    assert "out of time" in done.stdout + done.stderr
