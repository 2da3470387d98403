"""The happening encoding on the validator's small problems: minimal bounds, valid plans."""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.backend_registry import make_backend
from smtplan_amao.decode import decode
from smtplan_amao.deepen import deepen
from smtplan_amao.encode_happening import HappeningEncoder
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import parse_plan
from smtplan_amao.validate import validate

FIX = Path(__file__).parent / "fixtures" / "validator"

# (domain, problem, minimal bound with the default preset)
CASES = [
    ("tank", "tank", 1),
    ("angle", "angle", 1),  # the wrap inside the interval (2 with no-wrap)
    ("cascade", "cascade", 0),
    ("fall", "fall", 1),
    ("fall", "fall-irrational", 1),
    ("two-rates", "two-rates", 1),
]


def solve(domain: str, problem: str, backend: str = "z3", config: EncodingConfig | None = None):
    task = load_task(FIX / f"{domain}-domain.pddl", FIX / f"{problem}-problem.pddl")
    enc = HappeningEncoder(task, config or EncodingConfig(), make_backend(backend))
    result = deepen(enc, range(0, 6), None)
    return task, enc, result


@pytest.mark.parametrize("backend", ["z3", "pysmt", "yices"])
@pytest.mark.parametrize(("domain", "problem", "bound"), CASES)
def test_minimal_bound_and_valid_plan(domain: str, problem: str, bound: int, backend: str) -> None:
    task, enc, result = solve(domain, problem, backend)
    assert result.status == "sat"
    assert result.bound == bound
    assert [r.result for r in result.records] == ["unsat"] * bound + ["sat"]
    plan, report = decode(task, enc, bound)
    assert report.valid, report.describe()


def test_livelock_is_never_planned() -> None:
    # The only way to reach (on) enables an event that stays enabled: no valid plan.
    _, _, result = solve("livelock", "livelock")
    assert result.status == "unsat"


def test_an_event_a_process_undoes_is_a_livelock() -> None:
    # The pump sets (flag) again after (clear) fired: the validator's livelock. Before
    # the encoder re-applied process effects after every level, it planned this.
    task, _, result = solve("flag-fight", "flag-fight")
    assert result.status == "unsat"
    plan = parse_plan("0: (start)\n; end 2\n")
    assert validate(task, plan).failure.kind == "livelock"


@pytest.mark.parametrize("backend", ["z3", "pysmt"])
def test_an_event_that_clears_a_running_process_s_flag_once_is_planned(backend: str) -> None:
    # (half) clears the pump's flag at x = 5, which the pump passes at once: the flag
    # holds just after the instant, so the event fires once (before the encoder read the
    # process effects just after now only, this was a livelock and had no plan)
    task, enc, result = solve("flag-pass", "flag-pass", backend)
    assert result.status == "sat"
    plan, report = decode(task, enc, result.bound)
    assert report.valid, report.describe()
    assert any("(half)" in h.events for h in report.happenings)


def test_irrational_event_time_gives_rational_plan() -> None:
    task, enc, result = solve("fall", "fall-irrational")
    plan, report = decode(task, enc, result.bound)
    assert report.valid
    assert all(step.time.denominator > 0 for step in plan.steps)
    assert plan.end() ** 2 >= 5  # the landing at sqrt(5) comes before the end
