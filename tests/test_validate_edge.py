"""Validator edge cases: limits, livelock bounds, chattering, conflicts, undefined values."""

from fractions import Fraction

from smtplan_amao import ir
from smtplan_amao.plan import Plan, parse_plan
from smtplan_amao.poly import Poly
from smtplan_amao.validate import sample, simulate, validate

X, Y = "(x)", "(y)"
x = Poly.var(X)


def task(events=(), processes=(), actions=(), goal=ir.TRUE, init=None, true=()):
    values = {X: Fraction(0)} if init is None else init
    return ir.Task(
        "d", "p", (), (), tuple(values), frozenset(true), values,
        tuple(actions), tuple(processes), tuple(events), goal,
    )  # fmt: skip


def proc(name, rate, pre=ir.TRUE, fluent=X):
    return ir.GroundProcess(name, pre, (ir.RateTerm(fluent, Poly.const(rate)),))


def event(name, pre, *effects):
    return ir.GroundEvent(name, pre, tuple(effects))


def assign(fluent, value):
    return ir.NumericEffect(fluent, "assign", Poly.const(value))


def test_equality_event_fires_at_exact_crossing():
    at = ir.Compare("=", x - Fraction(7, 3))
    hit = event("(hit)", ir.And((at, ir.Not(ir.Atom("(hit)")))), ir.BoolEffect("(hit)", True))
    t = task([hit], [proc("(p)", 1)], goal=ir.Atom("(hit)"))
    report = validate(t, Plan(end_time=Fraction(3)))
    assert report.valid and [h.time for h in report.happenings if h.events] == [Fraction(7, 3)]


def test_event_not_falsified_by_its_effect_is_a_livelock():
    hit = event("(hit)", ir.Compare("=", x - Fraction(7, 3)), ir.BoolEffect("(hit)", True))
    report = validate(task([hit], [proc("(p)", 1)]), Plan(end_time=Fraction(3)))
    assert report.failure.kind == "livelock" and report.failure.time == Fraction(7, 3)


def test_non_strict_event_touching_from_below_without_crossing():
    # x(t) = -(t - 1)^2 touches 0 at t = 1 only: x >= 0 fires there, x > 0 never does
    v = "(v)"
    fall = ir.GroundProcess(
        "(f)", ir.TRUE, (ir.RateTerm(X, Poly.var(v)), ir.RateTerm(v, Poly.const(-2)))
    )
    init = {X: Fraction(-1), v: Fraction(2)}
    touch = event(
        "(touch)", ir.And((ir.Compare(">=", x), ir.Not(ir.Atom("(t)")))), ir.BoolEffect("(t)", True)
    )
    report = validate(task([touch], [fall], init=init), Plan(end_time=Fraction(3)))
    assert [(h.time, h.events) for h in report.happenings if h.events] == [(1, ["(touch)"])]
    strict = event("(above)", ir.Compare(">", x), ir.BoolEffect("(t)", True))
    report = validate(task([strict], [fall], init=init), Plan(end_time=Fraction(3)))
    assert not [h for h in report.happenings if h.events]


def test_alternating_events_hit_the_cascade_bound():
    a = event("(a)", ir.Atom("(p)"), ir.BoolEffect("(p)", False), ir.BoolEffect("(q)", True))
    b = event("(b)", ir.Atom("(q)"), ir.BoolEffect("(q)", False), ir.BoolEffect("(p)", True))
    report = validate(task([a, b], true=["(p)"]), Plan(), max_cascade=20)
    assert report.failure.kind == "livelock" and "deeper than 20" in report.failure.message


def test_chattering_processes_are_reported():
    up = proc("(up)", 1, ir.Compare("<", x))
    down = proc("(down)", -1, ir.Compare(">=", x))
    report = validate(task(processes=[up, down]), Plan(end_time=Fraction(1)))
    assert report.failure.kind == "zeno" and "does not settle" in report.failure.message


def test_conflicting_event_effects():
    one = event("(one)", ir.TRUE, assign(X, 1))
    two = event("(two)", ir.TRUE, assign(X, 2))
    report = validate(task([one, two]), Plan())
    assert report.failure.kind == "effect" and "two different values" in report.failure.message


def test_undefined_fluent_in_precondition():
    act = ir.GroundAction("(go)", ir.Compare(">", Poly.var(Y)), ())
    report = validate(task(actions=[act]), parse_plan("0: (go)\n"))
    assert report.failure.kind == "undefined" and "(y) has no value" in report.failure.message


def test_goal_failure_describes_first_failed_conjunct():
    goal = ir.And((ir.Compare(">=", x - 1), ir.Atom("(never)")))
    report = validate(task(processes=[proc("(p)", 1)], goal=goal), Plan(end_time=Fraction(2)))
    text = report.describe()
    assert "goal does not hold" in text and "failed condition: (never)" in text
    assert "(x) = 2" in text


def test_sample_exact_states_between_happenings():
    wrap = event("(w)", ir.Compare(">=", x - 2), assign(X, 0))
    t = task([wrap], [proc("(p)", 1)])
    report = simulate(t, Plan(end_time=Fraction(5)))
    states = sample(t, report, [Fraction(1, 2), Fraction(2), Fraction(9, 4), Fraction(5)])
    assert [s.values[X] for s in states] == [Fraction(1, 2), 0, Fraction(1, 4), 1]


def test_process_turned_on_by_crossing():
    slope = proc("(slide)", -3, ir.Compare(">", x - 5), fluent=Y)
    init = {X: Fraction(0), Y: Fraction(100)}
    report = validate(
        task(processes=[proc("(p)", 2), slope], init=init), Plan(end_time=Fraction(4))
    )
    assert report.final_state.values == {X: 8, Y: Fraction(100 - 3 * 3 / 2)}
    assert [h.time for h in report.happenings] == [0, Fraction(5, 2), 4]


def test_zeno_bouncing_ball_hits_the_happening_bound():
    h, v = "(h)", "(v)"
    fall = ir.GroundProcess(
        "(fall)", ir.TRUE, (ir.RateTerm(h, -Poly.var(v)), ir.RateTerm(v, Poly.const(4)))
    )
    hit = ir.And((ir.Compare("<=", Poly.var(h)), ir.Compare(">", Poly.var(v))))
    bounce = event("(bounce)", hit, ir.NumericEffect(v, "assign", Poly.var(v) * Fraction(-1, 2)))
    t = task([bounce], [fall], init={h: Fraction(10), v: Fraction(0)})
    report = validate(t, Plan(end_time=Fraction(8)), max_happenings=30)
    assert report.failure.kind == "zeno"
    first = report.happenings[1]
    assert str(first.time) == "sqrt(5)" and str(first.state.values[v]) == "-2*sqrt(5)"


def test_cubic_motion_with_events_at_cube_root_instants():
    # x''' = 6 from rest: x = t^3, wrapped to 0 at x >= 2, so events at t^3 = 2, 4, ...
    v, a = "(v)", "(a)"
    jerk = ir.GroundProcess(
        "(j)",
        ir.TRUE,
        (ir.RateTerm(X, Poly.var(v)), ir.RateTerm(v, Poly.var(a)), ir.RateTerm(a, Poly.const(6))),
    )
    wrap = event("(w)", ir.Compare(">=", x - 2), assign(X, 0))
    t = task([wrap], [jerk], init={X: Fraction(0), v: Fraction(0), a: Fraction(0)})
    report = validate(t, Plan(end_time=Fraction(8, 5)))
    times = [h.time for h in report.happenings if h.events]
    assert [str(time) for time in times] == ["2**(1/3)", "2**(2/3)"]
    assert report.final_state.values[X] == Fraction(12, 125)
    assert report.final_state.values[a] == Fraction(48, 5)
