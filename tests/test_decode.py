"""Decoding: nonlinear models with long dyadic times give plans with short decimal times
when the validator accepts them (``tidy_times``)."""

from __future__ import annotations

import time
from fractions import Fraction

from smtplan_amao.decode import tidy_times
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES

CART = (FIXTURES / "decode" / "cart-domain.pddl", FIXTURES / "decode" / "cart-problem.pddl")


def _short(t: Fraction) -> bool:
    return (t * 10**12).denominator == 1


def test_optimised_cart_plan_has_short_times() -> None:
    task = load_task(*CART)
    out = plan_task(task, EncodingConfig(), bounds=range(0, 4), optimize=True, time_limit=120)
    assert out.status == "plan" and validate(task, out.plan).valid
    assert all(_short(s.time) for s in out.plan.steps) and _short(out.plan.end())


def test_tidy_rounds_a_valid_plan_and_keeps_it_valid() -> None:
    task = load_task(*CART)
    plan = plan_task(task, EncodingConfig(), bounds=range(0, 4), time_limit=120).plan
    tiny = Fraction(1, 2**60)  # a dyadic offset of the kind nonlinear models carry
    ugly = Plan(
        steps=[PlanStep(s.time + (tiny if s.time else 0), s.action) for s in plan.steps],
        end_time=plan.end() + tiny,
    )
    report = validate(task, ugly)
    assert report.valid, report.describe()
    tidy, tidy_report = tidy_times(task, ugly, report)
    assert tidy_report.valid and validate(task, tidy).valid
    assert all(_short(s.time) for s in tidy.steps) and _short(tidy.end())
    assert not all(_short(s.time) for s in ugly.steps)
    # past its deadline the pass gives the plan back as it is
    late, late_report = tidy_times(task, ugly, report, deadline=time.time() - 1)
    assert late is ugly and late_report is report


def test_layouts_give_every_irrational_instant_a_happening_of_its_own() -> None:
    from smtplan_amao.decode import _layouts

    act, idle = [[True]], [[False]]
    snap = [(act, Fraction(0)), (act, 17.4757), (act, 19.5244), (act, Fraction(27))]
    layouts = _layouts(snap)
    lengths = sorted(len(layout) for layout in layouts)
    assert lengths == [4, 5, 5, 6, 6]  # the model; one free happening; one per instant
    both = [lay for lay in layouts if len(lay) == 6 and lay[1][0] == idle]
    assert both and [e[0] for e in both[0]] == [act, idle, act, idle, act, act]
    assert [e[2] for e in both[0]][2:5:2] == ["up", "up"]


def test_a_model_without_rational_schedule_is_excluded_not_printed(monkeypatch) -> None:
    import smtplan_amao.planner as planner
    from smtplan_amao.decode import NoRationalSchedule, decode

    task = load_task(*CART)
    calls: list[int] = []

    def first_fails(task, enc, n, **kw):  # as if the first model's times were pinned irrational
        calls.append(n)
        if len(calls) == 1:
            raise NoRationalSchedule("pinned")
        return decode(task, enc, n, **kw)

    monkeypatch.setattr(planner, "decode", first_fails)
    out = plan_task(task, EncodingConfig(), bounds=range(0, 5), time_limit=120)
    assert out.status == "plan" and validate(task, out.plan).valid
    assert len(calls) >= 2 and out.bound >= calls[0]


def test_an_irrational_model_is_first_rounded_for_the_validator(monkeypatch) -> None:
    """When the model's times are irrational, nearby rational times that the validator
    accepts are taken without asking the solver again (``rationalise`` is not called)."""
    from smtplan_amao import decode as decode_module
    from smtplan_amao.planner import Search, _encoder

    task = load_task(*CART)
    config = EncodingConfig()
    enc = _encoder(task, config, Search("z3", range(0, 4), None, False, None, False), frozenset())
    n = next(k for k in range(4) if enc_check(enc, k))
    real = decode_module.read_plan

    def irrational(enc, n):  # the model's plan, as if its times had come out irrational
        plan, _ = real(enc, n)
        off = Fraction(1, 3 * 10**13)
        steps = [PlanStep(s.time + (off if s.time else 0), s.action) for s in plan.steps]
        return Plan(steps=steps, end_time=plan.end() + off), False

    def no_solver(*args, **kw):
        raise AssertionError("rationalise called although a rounding validates")

    monkeypatch.setattr(decode_module, "read_plan", irrational)
    monkeypatch.setattr(decode_module, "rationalise", no_solver)
    plan, report = decode_module.decode(task, enc, n)
    assert report.valid and validate(task, plan).valid
    assert all(_short(s.time) for s in plan.steps) and _short(plan.end())


def enc_check(enc, k: int) -> bool:
    while len(enc.happenings) <= k:
        enc.extend()
    return enc.b.check([enc.end_literal(k)], 60) == "sat"


def test_dyadic_times_below_a_trillionth_are_tidied_too_and_thirds_kept() -> None:
    from types import SimpleNamespace

    from smtplan_amao.plan_optimize import _tidy_if_long

    task = load_task(*CART)
    plan = plan_task(task, EncodingConfig(), bounds=range(0, 4), time_limit=120).plan
    offset = Fraction(1, 2**38)  # the optimiser's models: 38 decimal places, den < 10**12
    ugly = Plan(
        steps=[PlanStep(s.time + (offset if s.time else 0), s.action) for s in plan.steps],
        end_time=plan.end() + offset,
    )
    report = validate(task, ugly)
    assert report.valid, report.describe()
    enc = SimpleNamespace(config=EncodingConfig(), empty=None)
    tidy, tidy_report = _tidy_if_long(task, ugly, report, enc)
    assert tidy_report.valid and all((s.time * 10**9).denominator == 1 for s in tidy.steps)
    third = Plan(steps=[], end_time=Fraction(10, 3))  # an exact rational optimum stays
    assert _tidy_if_long(task, third, report, enc)[0] is third


def test_a_goal_agenda_search_tidies_its_own_plan() -> None:
    # the model's end is 1/3; a stage's plan (the next search starts at its end) is
    # tidied on its own, so the joined plan needs no pass of its own
    fixture = FIXTURES / "decode"
    task = load_task(fixture / "thirds-domain.pddl", fixture / "thirds-problem.pddl")
    out = plan_task(task, EncodingConfig(), bounds=range(0, 4), time_limit=60, stage=True)
    assert out.status == "plan" and validate(task, out.plan).valid
    assert _short(out.plan.end()) and out.plan.end() > Fraction(1, 3)


def _busy(*args, **kwargs):  # a validation that would run for minutes (here 10 s)
    until = time.monotonic() + 10
    while time.monotonic() < until:
        pass


def test_a_goal_agenda_search_tidies_within_its_time_box(monkeypatch) -> None:
    from smtplan_amao import decode as decode_module
    from smtplan_amao import planner

    monkeypatch.setattr(decode_module, "tidy_times", _busy)
    monkeypatch.setattr(planner, "STAGE_TIDY_S", 0.3)
    fixture = FIXTURES / "decode"
    task = load_task(fixture / "thirds-domain.pddl", fixture / "thirds-problem.pddl")
    began = time.monotonic()
    out = plan_task(task, EncodingConfig(), bounds=range(0, 4), time_limit=60, stage=True)
    assert time.monotonic() - began < 5  # the plan as the model gave it
    assert out.status == "plan" and out.plan.end() == Fraction(1, 3)
    assert validate(task, out.plan).valid


def test_rounding_an_irrational_model_is_time_boxed(monkeypatch) -> None:
    # a rounding whose validation would take minutes (sympy, events at irrational
    # instants) is given up after ROUNDING_S: the solver's rational schedule instead
    from smtplan_amao import decode as decode_module
    from smtplan_amao.backend_registry import make_backend
    from smtplan_amao.deepen import deepen
    from smtplan_amao.encode_happening import HappeningEncoder

    fix = FIXTURES / "validator"
    task = load_task(fix / "fall-domain.pddl", fix / "fall-irrational-problem.pddl")
    enc = HappeningEncoder(task, EncodingConfig(), make_backend("z3"))
    result = deepen(enc, range(0, 4), None)
    assert not decode_module.read_plan(enc, result.bound)[1]  # the model is irrational

    monkeypatch.setattr(decode_module, "_rounded", _busy)
    monkeypatch.setattr(decode_module, "ROUNDING_S", 0.3)
    began = time.monotonic()
    plan, report = decode_module.decode(task, enc, result.bound)
    assert time.monotonic() - began < 5
    assert report.valid and validate(task, plan).valid
