"""Processes whose flow has no polynomial closed form are kept inactive, not refused.

The fixture ``drag`` (``tests/fixtures/frozen/``): a cart whose quadratic drag
(``v' = -0.1 (v - 5)^2``) starts at ``v >= 5``. A plan that keeps ``v`` below 5 never
starts it and is exact; a problem that starts at ``v = 6`` needs its flow.
"""

from __future__ import annotations

import pytest

from smtplan_amao import ir
from smtplan_amao.cli import main
from smtplan_amao.encode_flows import non_polynomial, polynomial_part
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import ExitCode, InputError, UnsupportedFeature
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.poly import Poly
from smtplan_amao.validate import validate

from .conftest import FIXTURES

FROZEN = FIXTURES / "frozen"
DOMAIN = str(FROZEN / "drag-domain.pddl")


def task_of(problem: str) -> ir.Task:
    return load_task(FROZEN / "drag-domain.pddl", FROZEN / f"{problem}-problem.pddl")


def _process(name: str, fluent: str, rate: Poly) -> ir.GroundProcess:
    return ir.GroundProcess(name, ir.Truth(True), (ir.RateTerm(fluent, rate),))


def test_every_process_on_a_rate_cycle_is_named() -> None:
    rotation = (
        _process("turn-x", "x", Poly.var("y")),
        _process("turn-y", "y", Poly.var("x") * -1),
        _process("clock", "t", Poly.const(1)),
    )
    assert sorted(p.name for p, _ in non_polynomial(rotation)) == ["turn-x", "turn-y"]
    assert [p.name for p, _ in non_polynomial(task_of("slow").processes)] == ["(drag)"]


def test_the_polynomial_part_keeps_the_process_without_its_flow() -> None:
    part, frozen = polynomial_part(task_of("slow"))
    (drag,) = [p for p in part.processes if p.name == "(drag)"]
    assert drag.rates == () and drag.precondition == frozen[0][0].precondition


def test_a_plan_that_never_starts_the_drag_is_found_and_validates() -> None:
    task = task_of("slow")
    outcome = plan_task(task, EncodingConfig(), bounds=range(6))
    assert outcome.status == "plan"
    report = validate(task, outcome.plan)
    assert report.valid
    assert all("(drag)" not in h.processes for h in report.happenings)


def test_refuse_mode_names_the_flow() -> None:
    with pytest.raises(UnsupportedFeature, match="not polynomial in time"):
        plan_task(task_of("slow"), EncodingConfig(non_polynomial="refuse"), bounds=range(6))
    with pytest.raises(InputError, match="non_polynomial"):
        EncodingConfig(non_polynomial="sometimes")


def test_when_every_plan_needs_the_flow_the_answer_is_unsupported_not_no_plan(
    capsys: pytest.CaptureFixture[str],
) -> None:
    outcome = plan_task(task_of("fast"), EncodingConfig(), bounds=range(4))
    assert outcome.status == "no-plan-inactive" and outcome.reason == "(drag)"
    code = main(["plan", DOMAIN, str(FROZEN / "fast-problem.pddl"), "--bound-max", "3"])
    err = capsys.readouterr().err
    assert code == ExitCode.UNSUPPORTED
    assert "process (drag) is kept inactive" in err and "plans that start them" in err


def test_the_validator_says_it_cannot_simulate_the_drag(
    capsys: pytest.CaptureFixture[str],
) -> None:
    plan_file = FROZEN / "fast-wait.plan"
    report = validate(task_of("fast"), read_plan(plan_file))
    assert report.failure is not None and report.failure.kind == "unsupported"
    code = main(["validate", DOMAIN, str(FROZEN / "fast-problem.pddl"), str(plan_file)])
    assert code == ExitCode.UNSUPPORTED
    assert "cannot simulate exactly" in capsys.readouterr().out
