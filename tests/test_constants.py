"""The pass that folds fluents which are written but never changed (``constants``)."""

from __future__ import annotations

from fractions import Fraction

from smtplan_amao import ir
from smtplan_amao.constants import fold_condition
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.poly import Poly
from smtplan_amao.validate import validate

from .conftest import FIXTURES

RESET = FIXTURES / "constants"


def _task():
    return load_task(RESET / "reset-domain.pddl", RESET / "reset-problem.pddl")


def test_resets_to_the_initial_value_and_copies_of_constants_are_folded() -> None:
    task = _task()
    assert task.fluents == ("(bias)", "(x)")  # (bias) is increased, by 0 but increased
    assert {f: task.static_values[f] for f in ("(drift)", "(shadow)", "(gain)")} == {
        "(drift)": 0,
        "(shadow)": 0,  # copies (drift), so constant only once (drift) is folded
        "(gain)": 0,
    }
    (move,) = task.processes
    assert [r.rate for r in move.rates] == [Poly.const(2)]  # the zero drift rate is gone
    assert task.flow_kind() == "constant"


def test_operators_decided_false_by_a_constant_are_dropped() -> None:
    task = _task()
    names = {a.name for a in task.actions}
    assert names == {"(switch-on)", "(switch-off)", "(wobble)"}  # tune divides by (gain) = 0
    assert [e.name for e in task.events] == ["(settle)"]  # (never) needs (drift) > 0
    (settle,) = task.events
    assert settle.effects == ()  # both resets write the value they find
    switch_off = task.action("(switch-off)")
    assert switch_off.effects == (ir.BoolEffect("(on)", False),)


def test_a_fluent_that_changes_is_kept() -> None:
    x = Poly.var("(x)")
    folded = fold_condition(ir.Compare(">", x - Poly.var("(k)")), {"(k)": Poly.const(3)})
    assert folded == ir.Compare(">", x - 3)
    decided = fold_condition(ir.Compare(">", Poly.var("(k)")), {"(k)": Poly.const(3)})
    assert decided == ir.TRUE
    assert fold_condition(ir.Compare(">", x), {}) == ir.Compare(">", x)
    assert "(x)" in _task().init_values and _task().init_values["(x)"] == Fraction(0)


def test_the_validator_and_the_planner_on_the_folded_task() -> None:
    task = _task()
    assert validate(task, read_plan(RESET / "reset-valid.plan")).valid
    short = validate(task, read_plan(RESET / "reset-short.plan"))
    assert not short.valid and short.failure is not None and short.failure.kind == "goal"
    out = plan_task(task, EncodingConfig(), bounds=range(0, 4))
    assert out.status == "plan" and out.report is not None and out.report.valid
    assert validate(task, out.plan).valid
