"""Validator cases: known valid and known invalid plans on small PDDL+ problems."""

from fractions import Fraction

import pytest
import sympy

from smtplan_amao import ir
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep, parse_plan, read_plan
from smtplan_amao.poly import Poly
from smtplan_amao.validate import simulate, state_at, validate

from .conftest import FIXTURES

D = FIXTURES / "validator"


def run(domain: str, problem: str, plan: str):
    task = load_task(D / f"{domain}-domain.pddl", D / f"{problem}-problem.pddl")
    return task, validate(task, read_plan(D / f"{plan}.plan"))


def events_at(report):
    return [(h.time, h.events) for h in report.happenings if h.events]


def test_tank_valid_plan():
    _, report = run("tank", "tank", "tank-valid")
    assert report.valid, report.describe()
    assert report.final_state.values["(level)"] == 9
    assert "Plan valid" in report.describe()


def test_tank_overflow_event_fires_at_crossing_and_plan_fails():
    _, report = run("tank", "tank", "tank-overflow")
    assert not report.valid
    assert events_at(report) == [(5, ["(overflow)"])]
    failure = report.failure
    assert (failure.kind, failure.time, failure.happening) == ("precondition", 7, 2)
    assert failure.condition == "(filling)"
    assert "(flooded)" in failure.state.true
    assert "precondition of (close) fails" in report.describe()


def test_goal_at_end_time_after_last_action():
    _, report = run("tank", "tank", "tank-end-after")
    assert report.valid and report.end_time == Fraction(9, 2)
    assert report.happenings[-1].time == Fraction(9, 2)
    assert report.final_state.values["(level)"] == 9


def test_goal_at_late_end_time_sees_the_overflow():
    _, report = run("tank", "tank", "tank-end-late")
    assert not report.valid
    assert (report.failure.kind, report.failure.time) == ("goal", 6)
    assert report.failure.condition == "(not (flooded))"


def test_angle_wraps_at_360_through_event():
    _, report = run("angle", "angle", "angle-valid")
    assert report.valid, report.describe()
    assert events_at(report) == [(Fraction(5, 2), ["(back-to-zero l1)"])]
    assert report.final_state.values["(angle l1)"] == 10


def test_flow_event_fires_before_an_action_at_the_same_instant():
    _, report = run("angle", "angle", "angle-no-wrap")
    assert not report.valid
    assert report.failure.kind == "goal"
    assert report.final_state.values["(angle l1)"] == 0


def test_two_processes_add_their_rates():
    task, report = run("two-rates", "two-rates", "two-rates-valid")
    assert report.valid, report.describe()
    assert report.happenings[1].processes == ("(pa)", "(pb)")
    assert state_at(task, report, Fraction(2)).values["(x)"] == 4


def test_two_processes_wrong_stop_time():
    _, report = run("two-rates", "two-rates", "two-rates-wrong")
    assert not report.valid
    assert report.final_state.values["(x)"] == 10
    assert report.failure.condition == "(= (x) 7)"


def test_constant_acceleration_rational_landing():
    _, report = run("fall", "fall", "fall-valid")
    assert report.valid, report.describe()
    assert events_at(report) == [(2, ["(land)"])]


def test_constant_acceleration_too_early_end():
    _, report = run("fall", "fall", "fall-too-early")
    assert not report.valid and report.failure.condition == "(landed)"
    assert report.final_state.values["(height)"] == Fraction(3999, 500000)


def test_constant_acceleration_irrational_crossing_time():
    task, report = run("fall", "fall-irrational", "fall-irrational-valid")
    assert report.valid, report.describe()
    ((time, names),) = events_at(report)
    assert names == ["(land)"] and sympy.simplify(time - sympy.sqrt(5)) == 0
    assert state_at(task, report, Fraction(1)).values["(height)"] == 8


def test_constant_acceleration_irrational_just_before():
    _, report = run("fall", "fall-irrational", "fall-irrational-early")
    assert not report.valid and report.failure.kind == "goal"
    assert report.final_state.values["(height)"] == Fraction(19, 31250)


def test_event_cascade_of_two_steps_fired_by_action():
    _, report = run("cascade", "cascade", "cascade-valid")
    assert report.valid, report.describe()
    assert events_at(report) == [(Fraction(3, 2), ["(light)", "(ring)"])]
    assert report.final_state.values["(count)"] == 2


def test_livelock_is_reported():
    _, report = run("livelock", "livelock", "livelock")
    assert not report.valid
    assert report.failure.kind == "livelock"
    assert "(tick)" in report.failure.message


# -- cases built directly in the IR ------------------------------------------
X = "(x)"


def make_task(events=(), processes=(), actions=(), goal=ir.TRUE, init=None, true=()):
    return ir.Task(
        "d",
        "p",
        (),
        ("(on)",),
        (X,),
        frozenset(true),
        init or {X: Fraction(0)},
        tuple(actions),
        tuple(processes),
        tuple(events),
        goal,
    )


def rising(rate=1, pre=ir.TRUE):
    return ir.GroundProcess("(rise)", pre, (ir.RateTerm(X, Poly.const(rate)),))


def test_strict_threshold_fires_at_crossing_instant():
    wrap = ir.GroundEvent(
        "(wrap)",
        ir.Compare(">", Poly.var(X) - 360),
        (ir.NumericEffect(X, "assign", Poly.const(0)),),
    )
    task = make_task(events=[wrap], processes=[rising(3)], init={X: Fraction(350)})
    report = validate(task, Plan(end_time=Fraction(5)))
    assert events_at(report) == [(Fraction(10, 3), ["(wrap)"])]
    assert report.final_state.values[X] == 5


def test_strict_threshold_from_above_while_decreasing():
    low = ir.GroundEvent(
        "(low)", ir.Compare("<", Poly.var(X)), (ir.NumericEffect(X, "assign", Poly.const(359)),)
    )
    task = make_task(events=[low], processes=[rising(-2)], init={X: Fraction(1)})
    report = validate(task, Plan(end_time=Fraction(1)))
    assert events_at(report) == [(Fraction(1, 2), ["(low)"])]
    assert report.final_state.values[X] == 358


def test_event_checked_on_initial_state():
    ev = ir.GroundEvent(
        "(init-ev)",
        ir.Compare(">=", Poly.var(X) - 1),
        (ir.NumericEffect(X, "assign", Poly.const(0)),),
    )
    report = validate(make_task(events=[ev], init={X: Fraction(5)}), Plan())
    assert events_at(report) == [(0, ["(init-ev)"])]


def test_process_switches_off_at_threshold():
    proc = rising(2, ir.Compare("<", Poly.var(X) - 3))
    report = validate(make_task(processes=[proc]), Plan(end_time=Fraction(10)))
    assert report.final_state.values[X] == 3
    assert [h.time for h in report.happenings] == [0, Fraction(3, 2), 10]
    assert report.happenings[1].processes == ()


def test_process_boolean_effect_takes_effect_when_active():
    proc = ir.GroundProcess(
        "(gravity)",
        ir.Compare(">", Poly.var(X) - 180),
        (ir.RateTerm(X, Poly.const(1)),),
        (ir.BoolEffect("(falling)", True),),
    )
    task = make_task(processes=[proc], init={X: Fraction(170)}, goal=ir.Atom("(falling)"))
    assert not validate(task, Plan(end_time=Fraction(5))).valid
    mover = rising(1, ir.Atom("(on)"))
    task = make_task(
        processes=[proc, mover], init={X: Fraction(170)}, goal=ir.Atom("(falling)"), true=["(on)"]
    )
    report = validate(task, Plan(end_time=Fraction(15)))
    assert report.valid, report.describe()
    switch = [h for h in report.happenings if h.time == 10][0]
    assert "(falling)" in switch.state.true and "(gravity)" in switch.processes


def test_unknown_action_is_a_violation():
    report = validate(make_task(), parse_plan("1: (fly)\n"))
    assert report.failure.kind == "unknown-action" and "(fly)" in report.failure.message


def test_actions_at_one_instant_see_each_other_in_plan_order():
    on = ir.GroundAction("(on)", ir.Not(ir.Atom("(on)")), (ir.BoolEffect("(on)", True),))
    use = ir.GroundAction(
        "(use)", ir.Atom("(on)"), (ir.NumericEffect(X, "increase", Poly.const(1)),)
    )
    task = make_task(actions=[on, use], goal=ir.Compare("=", Poly.var(X) - 1))
    assert validate(task, parse_plan("1: (on)\n1: (use)\n")).valid
    bad = validate(task, parse_plan("1: (use)\n1: (on)\n"))
    assert bad.failure.kind == "precondition" and bad.failure.condition == "(on)"


def test_simulate_prefix_until():
    task = make_task(processes=[rising(2)])
    result = simulate(task, Plan(end_time=Fraction(100)), until=Fraction(3))
    assert result.valid and result.final_state.values[X] == 6


def test_non_polynomial_flow_is_reported_as_not_simulable():
    grow = ir.GroundProcess("(grow)", ir.TRUE, (ir.RateTerm(X, Poly.var(X)),))
    report = validate(
        make_task(processes=[grow], init={X: Fraction(1)}), Plan(end_time=Fraction(1))
    )
    assert report.failure is not None and report.failure.kind == "unsupported"
    assert "no polynomial closed form" in report.describe()


def test_report_json_has_exact_and_float_times():
    _, report = run("fall", "fall-irrational", "fall-irrational-valid")
    data = report.to_json()
    assert data["status"] == "valid" and data["failure"] is None
    land = [h for h in data["happenings"] if h["events"]][0]
    assert land["time"] == "sqrt(5)" and land["time_float"] == pytest.approx(2.2360679)
    assert data["end_time"] == "2.237"


def test_failed_report_json():
    _, report = run("tank", "tank", "tank-overflow")
    failure = report.to_json()["failure"]
    assert failure["kind"] == "precondition" and failure["time"] == "7.000"
    assert failure["state"]["true"] == ["(flooded)"]


def test_plan_step_order_within_instant_from_code():
    plan = Plan([PlanStep(Fraction(0), "(fly)")])
    assert validate(make_task(), plan).failure.happening == 0


def test_amao_original_formulation_gravity_boolean_effect_and_wrap():
    task, report = run("amao-mini", "amao-mini", "amao-mini-valid")
    assert report.valid, report.describe()
    stop = report.happenings[1]
    assert stop.time == 4 and stop.processes == ("(gravity-increase l2)",)
    assert "(increasing_angle-gravity l2)" in stop.state.true
    assert report.happenings[2].time == 344
    assert report.happenings[2].order == ["event (back-to-zero l2 zaxes)"]
    assert state_at(task, report, Fraction(2)).values["(angle l2 zaxes)"] == 180


def test_amao_original_formulation_goal_before_wrap():
    _, report = run("amao-mini", "amao-mini", "amao-mini-short")
    assert not report.valid
    assert report.failure.condition == "(= (angle l2 zaxes) 0)"
    assert report.final_state.values["(angle l2 zaxes)"] == Fraction(1439, 4)


def test_a_running_process_s_flag_holds_just_after_the_instant():
    # (half) clears the pump's flag at x = 5; the pump runs on, so its flag holds just
    # after the instant and on the interval, and (half) is not enabled again there
    _, report = run("flag-pass", "flag-pass", "flag-pass")
    assert report.valid, report.describe()
    assert events_at(report) == [(5, ["(half)"])]
    at_five = next(h for h in report.happenings if h.time == 5)
    assert "(flag)" in at_five.state.true and "(passed)" in at_five.state.true


def test_an_event_a_running_process_undoes_just_after_now_is_a_livelock():
    # (clear) reads the flag only: the pump sets it again just after now, where the
    # event holds again
    task = load_task(D / "flag-fight-domain.pddl", D / "flag-fight-problem.pddl")
    report = validate(task, parse_plan("0: (start)\n; end 2\n"))
    assert report.failure.kind == "livelock" and "(clear)" in report.failure.message
