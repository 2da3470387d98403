"""Derived predicates: read, expanded by the grounder into their bodies (a derived
numeric condition, one derived predicate over another), and the inputs refused."""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.cli import main
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES

DER = FIXTURES / "derived"
ROOMS = (DER / "rooms-domain.pddl", DER / "rooms-problem.pddl")


@pytest.mark.parametrize(
    ("plan", "kind"),
    [
        ("rooms-valid", None),
        ("rooms-off-too-soon", "precondition"),  # (warm a) false at 18 degrees
        ("rooms-overheated", "goal"),
        ("rooms-one-room", "goal"),  # (all-warm) false: a is cold
    ],
)
def test_known_plans(plan: str, kind: str | None) -> None:
    report = validate(load_task(*ROOMS), read_plan(DER / f"{plan}.plan"))
    if kind is None:
        assert report.valid, report.describe()
    else:
        assert not report.valid and report.failure.kind == kind, report.describe()


def test_derived_atoms_become_their_bodies() -> None:
    task = load_task(*ROOMS)
    assert not any("warm" in atom for atom in task.atoms)  # expanded, never a state atom
    off = next(a for a in task.actions if a.name == "(heat-off a)")
    assert "(temp a)" in str(off.precondition)


def test_planner_plans_validate() -> None:
    task = load_task(*ROOMS)
    out = plan_task(task, EncodingConfig(), bounds=range(0, 8))
    assert out.status == "plan" and out.report is not None and out.report.valid


def _domain(tmp_path: Path, derived: str, extra: str = "") -> tuple[str, str]:
    domain = tmp_path / "d.pddl"
    domain.write_text(
        "(define (domain d) (:requirements :derived-predicates)\n"
        " (:predicates (p) (q) (r))\n"
        f" {derived}\n"
        f" (:action go :parameters () :precondition (q) :effect (and (p) {extra})))\n"
    )
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem x) (:domain d) (:init (p)) (:goal (q)))")
    return str(domain), str(problem)


@pytest.mark.parametrize(
    ("derived", "extra", "code", "message"),
    [
        ("(:derived (q) (r)) (:derived (r) (q))", "", 34, "recursive derived predicates"),
        ("(:derived (q) (p))", "(q)", 30, "'q' is changed by an effect"),
        ("(:derived (q) (p)) (:derived (q) (r))", "", 30, "a second rule"),
        ("(:derived (q ?x) (p))", "", 30, "arity differs"),
        ("(:derived (q))", "", 30, "expected (:derived (p ?x - type) condition)"),
    ],
)
def test_bad_derived_predicates(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    derived: str,
    extra: str,
    code: int,
    message: str,
) -> None:
    domain, problem = _domain(tmp_path, derived, extra)
    assert main(["plan", domain, problem]) == code
    err = capsys.readouterr().err
    assert message in err and f"{domain}:3:" in err and "Traceback" not in err


def test_a_derived_fact_in_init_is_an_input_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain, problem = _domain(tmp_path, "(:derived (q) (p))")
    Path(problem).write_text("(define (problem x) (:domain d) (:init (p) (q)) (:goal (q)))")
    assert main(["plan", domain, problem]) == 30
    assert "derived predicate 'q' in :init" in capsys.readouterr().err


def test_a_goal_on_a_derived_predicate_plans(tmp_path: Path) -> None:
    domain, problem = _domain(tmp_path, "(:derived (q) (p))")
    out = plan_task(load_task(domain, problem), EncodingConfig(), bounds=range(0, 3))
    assert out.status == "plan" and out.bound == 0  # (p) holds at the start, so (q) does


def test_a_timed_derived_fact_is_an_input_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain, problem = _domain(tmp_path, "(:derived (q) (p))")
    Path(problem).write_text("(define (problem x) (:domain d) (:init (at 5 (q))) (:goal (q)))")
    assert main(["plan", domain, problem]) == 30
    assert "derived predicate 'q' in :init" in capsys.readouterr().err
