"""The AMAO domains at 3 and 4 links: plans found within the witness's happenings, validated.

The problems and witness plans are copies of generator output (``tests/fixtures/planner``):
each witness is a plan that the validator accepts, built without the SMT planner. Its
number of happenings bounds the bound at which the planner must find a plan
(completeness): every validator happening needs one of ours, and a time point with more
actions than slots needs extra happenings at the same instant.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

ROOT = Path(__file__).resolve().parent.parent
FIX = Path(__file__).parent / "fixtures" / "planner"
GRAVITY = {"nog": "nog", "mcu-0.5": "mcu", "mcua-0.5": "mcua"}
ALL3 = [(f, g, t) for f in ("original", "modified") for g in GRAVITY for t in ("n03-t1", "n03-t2")]
# MCUA (nonlinear) takes z3 from seconds to minutes, and some decodings need the slow
# grid fallback: only in the slow run
HARD = [case for case in ALL3 if case[1] == "mcua-0.5"]
FAST = [case for case in ALL3 if case not in HARD]
MORE = HARD + [(f, g, "n04-t1") for f in ("original", "modified") for g in GRAVITY]


def witness_bound(task, plan, slots: int) -> int:
    report = validate(task, plan)
    assert report.valid, report.describe()
    extra = sum(max(0, -(-len(steps) // slots) - 1) for _, steps in plan.happenings())
    return len(report.happenings) - 1 + extra


def check(formulation: str, gravity: str, name: str) -> None:
    domain = ROOT / "domains" / f"{GRAVITY[gravity]}-{formulation}.pddl"
    task = load_task(domain, FIX / f"{formulation}-{gravity}-{name}.pddl")
    config = EncodingConfig()
    limit = witness_bound(task, read_plan(FIX / f"{gravity}-{name}.plan"), 2)
    out = plan_task(task, config, bounds=range(0, limit + 1), time_limit=120)
    assert out.status == "plan", (out.status, out.reason)
    assert out.bound is not None and out.bound <= limit
    assert out.report is not None and out.report.valid
    assert validate(task, out.plan).valid  # once more, from the returned plan alone


@pytest.mark.parametrize(("formulation", "gravity", "name"), FAST)
def test_three_links(formulation: str, gravity: str, name: str) -> None:
    check(formulation, gravity, name)


@pytest.mark.slow
@pytest.mark.parametrize(("formulation", "gravity", "name"), MORE)
def test_four_links(formulation: str, gravity: str, name: str) -> None:
    check(formulation, gravity, name)


def _suite(keep) -> list[tuple[str, str, str]]:
    """(domain, problem, witness) of the committed suite's rows that ``keep`` accepts."""
    import csv

    with (ROOT / "instances" / "manifest.csv").open(newline="") as handle:
        rows = [r for r in csv.DictReader(handle) if keep(r)]
    return [(r["domain"], r["problem"], r["witness"]) for r in rows]


def check_suite(domain: str, problem: str, witness: str, time_limit: float) -> None:
    """The planner's plan validates, at a bound no larger than the witness needs."""
    task = load_task(ROOT / domain, ROOT / "instances" / problem)
    limit = witness_bound(task, read_plan(ROOT / "instances" / witness), 2)
    out = plan_task(task, EncodingConfig(), bounds=range(0, limit + 1), time_limit=time_limit)
    assert out.status == "plan", (out.status, out.reason)
    assert out.bound is not None and out.bound <= limit
    assert validate(task, out.plan).valid


LINEAR_SMALL = _suite(lambda r: int(r["links"]) <= 5 and r["gravity"] != "mcua")
MCUA_SMALL = _suite(lambda r: int(r["links"]) <= 5 and r["gravity"] == "mcua")
LARGER = _suite(lambda r: int(r["links"]) > 5)


@pytest.mark.parametrize(("domain", "problem", "witness"), LINEAR_SMALL)
def test_suite_nog_and_mcu_up_to_five_links(domain: str, problem: str, witness: str) -> None:
    check_suite(domain, problem, witness, time_limit=120)


@pytest.mark.parametrize(("domain", "problem", "witness"), MCUA_SMALL)
def test_suite_mcua_up_to_five_links(domain: str, problem: str, witness: str) -> None:
    # 0.4 to 38 s each, 6.5 min for the 60 (2 cores, beside a benchmark, 2026-12-13)
    check_suite(domain, problem, witness, time_limit=300)


@pytest.mark.slow
@pytest.mark.parametrize(("domain", "problem", "witness"), LARGER)
def test_suite_the_rest(domain: str, problem: str, witness: str) -> None:
    check_suite(domain, problem, witness, time_limit=300)
