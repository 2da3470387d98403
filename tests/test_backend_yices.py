"""The Yices back end: its logic, its values, its timeout, and plans it finds validated."""

from __future__ import annotations

import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao import backend_yices
from smtplan_amao.backend_yices import YicesBackend, YicesFailed, answer_value
from smtplan_amao.errors import InputError

ROOT = Path(__file__).resolve().parent.parent


def test_a_linear_formula_is_checked_as_qf_lra_and_its_values_are_exact() -> None:
    b = YicesBackend()
    x, p = b.real("x"), b.boolean("p")
    b.constrain(b.implies(p, b.cmp(">", b.mul([b.num(3), x]), b.num(7))))
    b.constrain(b.cmp("<", x, b.num(Fraction(5, 2))))
    assert b.check([p], None) == "sat"
    assert b.logic == "QF_LRA"
    value = b.value(x)
    assert isinstance(value, Fraction) and Fraction(7, 3) < value < Fraction(5, 2)
    assert b.value(p) is True
    assert b.check([b.cmp(">", x, b.num(3))], None) == "unsat"  # the assumption only
    assert b.check([], None) == "sat"


def test_a_product_of_unknowns_switches_to_qf_nra() -> None:
    b = YicesBackend()
    x = b.real("x")
    b.constrain(b.cmp("=", b.mul([x, x]), b.num(2)))
    assert b.check([b.cmp(">", x, b.num(0))], None) == "sat"
    assert b.logic == "QF_NRA"
    value = b.value(x)
    assert isinstance(value, float) and abs(value - 2**0.5) < 1e-6  # irrational: a float


def test_a_check_past_its_timeout_is_unknown_and_the_process_is_gone() -> None:
    b = YicesBackend()
    _pigeons(b, 12, 11)
    assert b.check([], 0.2) == "unknown"
    assert b.reason == "timeout" and b.proc is None
    b.reset()
    b.constrain(b.boolean("p0h0"))
    assert b.check([], None) == "sat"


def test_yices_answers_are_read_exactly() -> None:
    assert answer_value("((x (/ 10 3)))") == Fraction(10, 3)
    assert answer_value("((x (- (/ 1 4))))") == Fraction(-1, 4)
    approximate = answer_value("((x -2.449490))")  # an irrational value, rounded by Yices
    assert isinstance(approximate, float) and approximate == -2.44949
    assert answer_value("((p false))") is False
    assert answer_value("(((+ x 1) (/ 13 3)))") == Fraction(13, 3)
    with pytest.raises(ValueError):
        answer_value("((x (root-obj (+ (^ x 2) (- 2)) 2)))")


def test_an_error_of_yices_is_reported() -> None:
    b = YicesBackend()
    b.constrain(b.cmp(">", b.real("x"), b.num(0)))
    b.sent.append("(assert (> undeclared 0))\n")
    with pytest.raises(YicesFailed, match="undeclared"):
        b.check([], None)


def test_without_the_binary_the_backend_names_the_extra(monkeypatch) -> None:
    monkeypatch.setattr(backend_yices, "BINARY", "no-such-yices-binary")
    with pytest.raises(InputError, match="yices"):
        YicesBackend()


def test_the_cli_prints_a_validated_plan_with_yices() -> None:
    run = subprocess.run(
        [sys.executable, "-m", "smtplan_amao.cli", "plan", "--backend", "yices"]
        + [str(ROOT / "domains/mcu-modified.pddl")]
        + [str(ROOT / "instances/problems/modified/mcu-1/n03-t1.pddl"), "--format", "json"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert '"status": "plan"' in run.stdout.replace("'", '"')


def test_a_solver_that_dies_by_itself_is_reported_with_its_words(tmp_path) -> None:
    fake = tmp_path / "yices-smt2"  # stands for a Yices that runs out of memory
    fake.write_text("#!/bin/sh\nhead -c 1 >/dev/null\necho 'Out of memory' >&2\nexit 16\n")
    fake.chmod(0o755)
    b = YicesBackend()
    b.binary = str(fake)
    b.constrain(b.cmp(">", b.real("x"), b.num(0)))
    assert b.check([], 10.0) == "unknown"
    assert "memory" in b.reason and "16" in b.reason


def _pigeons(b: YicesBackend, pigeons: int, holes: int) -> None:
    """The pigeonhole principle: exponential for CDCL solvers (a check that runs long)."""
    at = [[b.boolean(f"p{i}h{j}") for j in range(holes)] for i in range(pigeons)]
    for row in at:
        b.constrain(b.or_(row))
    for j in range(holes):
        for i in range(pigeons):
            for k in range(i):
                b.constrain(b.not_(b.and_([at[i][j], at[k][j]])))


def _long_check(pids) -> None:
    import threading
    import time

    b = YicesBackend()
    _pigeons(b, 14, 13)

    def report() -> None:
        while b.proc is None:
            time.sleep(0.01)
        pids.put(b.proc.pid)

    threading.Thread(target=report, daemon=True).start()
    b.check([], None)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_the_solver_dies_with_a_planner_killed_outright() -> None:
    import multiprocessing
    import os
    import signal
    import time

    context = multiprocessing.get_context("fork")  # as a portfolio's members
    pids = context.Queue()
    member = context.Process(target=_long_check, args=(pids,))
    member.start()
    pid = pids.get(timeout=30)
    os.kill(member.pid, signal.SIGKILL)  # how a portfolio stops the members that lost
    member.join()
    for _ in range(100):
        try:
            state = Path(f"/proc/{pid}/stat").read_text().split()[2]
        except FileNotFoundError:
            return
        if state == "Z":
            return
        time.sleep(0.05)
    os.kill(pid, signal.SIGKILL)
    pytest.fail("yices-smt2 outlived the process that started it")


def _under_cpu_limit(seconds: int, spend: float, found) -> None:
    """In a fresh process with a CPU limit of ``seconds``: ``spend`` seconds of CPU
    first, then a long check; what ends it, with the solver's CPU limit, put on ``found``."""
    import resource
    import time

    from smtplan_amao.errors import OutOfTime

    resource.setrlimit(resource.RLIMIT_CPU, (seconds, seconds + 5))
    while time.process_time() < spend:
        pass
    b = YicesBackend()
    _pigeons(b, 14, 13)
    limits: list[str] = []
    real_start = b._start

    def start() -> None:  # the solver's own limit, read while it runs
        real_start()
        text = Path(f"/proc/{b.proc.pid}/limits").read_text()
        limits.extend(line.split()[3] for line in text.splitlines() if "cpu time" in line)

    b._start = start
    try:
        found.put(("answer", b.check([], None), limits))
    except OutOfTime as exc:
        found.put(("out of time", str(exc), limits))


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc and RLIMIT_CPU")
@pytest.mark.parametrize(("spend", "limit"), [(0.0, 4), (2.0, 2), (3.5, None)])
def test_a_solver_process_gets_only_what_is_left_of_the_cpu_limit(spend, limit) -> None:
    import multiprocessing

    context = multiprocessing.get_context("fork")
    found = context.Queue()
    member = context.Process(target=_under_cpu_limit, args=(4, spend, found))
    member.start()
    kind, what, limits = found.get(timeout=60)
    member.join()
    assert kind == "out of time", what  # the pigeons outlast 4 s; the planner is not killed
    if limit is not None:  # the solver ran, with the 4 s less what the process had used
        assert "yices-smt2" in what and limits and int(limits[0]) <= limit
    else:  # 3.5 of the 4 s spent: no solver started
        assert "planner" in what and not limits
