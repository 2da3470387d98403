"""Continuous effects under ``when`` in a process: the process is split per condition.

The fixture ``turbo`` (``tests/fixtures/when-rates/``): ``run`` moves x at 1/s, and at
3/s more while ``(boost)`` holds, burning fuel; an event ends the boost at fuel 0.
"""

from __future__ import annotations

import pytest

from smtplan_amao import ir
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.errors import UnsupportedFeature
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.poly import Poly
from smtplan_amao.split_rates import ConditionalRates, split_process
from smtplan_amao.validate import validate

from .conftest import FIXTURES

TURBO = FIXTURES / "when-rates"


def turbo() -> ir.Task:
    return load_task(TURBO / "turbo-domain.pddl", TURBO / "turbo-problem.pddl")


def test_the_process_becomes_one_variant_per_truth_of_its_condition() -> None:
    variants = {p.name: p for p in turbo().processes}
    assert sorted(variants) == ["(run)[when 0]", "(run)[when 1]"]
    on, off = variants["(run)[when 1]"], variants["(run)[when 0]"]
    assert on.precondition == ir.And((ir.Atom("(on)"), ir.Atom("(boost)")))
    assert off.precondition == ir.And((ir.Atom("(on)"), ir.Not(ir.Atom("(boost)"))))
    assert [(r.fluent, r.rate) for r in on.rates] == [
        ("(x)", Poly.const(1)),
        ("(x)", Poly.const(3)),
        ("(fuel)", Poly.const(-1)),
    ]
    assert [(r.fluent, r.rate) for r in off.rates] == [("(x)", Poly.const(1))]


def test_the_validator_runs_the_boost_until_the_fuel_is_out() -> None:
    assert validate(turbo(), read_plan(TURBO / "turbo-valid.plan")).valid
    report = validate(turbo(), read_plan(TURBO / "turbo-short.plan"))
    assert not report.valid and "goal does not hold" in report.describe()


def test_the_planner_boosts_and_its_plan_validates() -> None:
    task = turbo()
    outcome = plan_task(task, EncodingConfig(), bounds=range(6))
    assert outcome.status == "plan" and validate(task, outcome.plan).valid
    assert "(turbo)" in [s.action for s in outcome.plan.steps]


def test_too_many_conditions_are_unsupported() -> None:
    rate = ir.RateTerm("(x)", Poly.const(1))
    whens = [ConditionalRates(ir.Atom(f"(c{k})"), (rate,)) for k in range(7)]
    with pytest.raises(UnsupportedFeature, match="more than 6 conditional"):
        split_process("(p)", ir.TRUE, whens, ())
