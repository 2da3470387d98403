"""Property: the exact simulation agrees with a fine-step float Euler simulation.

Random linear problems: fluents driven by constant-rate processes (several may act
on one fluent) switched by actions at random times, and wrap-around events
``x >= c -> x := 0``. The float side is the approximation; the tolerance covers
its error (one step of overshoot per wrap and per switch).
"""

from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from smtplan_amao import ir
from smtplan_amao.plan import Plan, PlanStep
from smtplan_amao.poly import Poly
from smtplan_amao.validate import simulate

DT = 1e-3
rationals = st.fractions(min_value=-3, max_value=3, max_denominator=8)


@st.composite
def problems(draw):
    n_fluents = draw(st.integers(1, 2))
    fluents = [f"(x{i})" for i in range(n_fluents)]
    procs = []
    for j in range(draw(st.integers(1, 3))):
        fluent = draw(st.sampled_from(fluents))
        procs.append((f"(p{j})", f"(on{j})", fluent, draw(rationals)))
    limits = {f: draw(st.fractions(min_value=1, max_value=6, max_denominator=4)) for f in fluents}
    times = draw(st.lists(st.fractions(0, 8, max_denominator=8), max_size=5))
    switches = [(t, draw(st.integers(0, len(procs) - 1))) for t in sorted(times)]
    end = draw(st.fractions(0, 10, max_denominator=4))
    return fluents, procs, limits, switches, max([end, *times])


def build(fluents, procs, limits, switches, end):
    processes = tuple(
        ir.GroundProcess(name, ir.Atom(atom), (ir.RateTerm(f, Poly.const(r)),))
        for name, atom, f, r in procs
    )
    events = tuple(
        ir.GroundEvent(
            f"(wrap {f})",
            ir.Compare(">=", Poly.var(f) - c),
            (ir.NumericEffect(f, "assign", Poly.const(0)),),
        )
        for f, c in limits.items()
    )
    actions = tuple(
        ir.GroundAction(
            f"(toggle {j})",
            ir.TRUE,
            (
                ir.ConditionalEffect(ir.Atom(atom), (ir.BoolEffect(atom, False),)),
                ir.ConditionalEffect(ir.Not(ir.Atom(atom)), (ir.BoolEffect(atom, True),)),
            ),
        )
        for j, (_, atom, _, _) in enumerate(procs)
    )
    init = {f: Fraction(0) for f in fluents}
    task = ir.Task(
        "p", "p", (), (), tuple(fluents), frozenset(), init, actions, processes, events, ir.TRUE
    )
    plan = Plan([PlanStep(t, f"(toggle {j})") for t, j in switches], end_time=end)
    return task, plan


def euler(fluents, procs, limits, switches, end):
    x = {f: 0.0 for f in fluents}
    on = [False] * len(procs)
    t, wraps = 0.0, 0
    for target, j in [*((float(s), j) for s, j in switches), (float(end), None)]:
        while t < target - 1e-12:
            h = min(DT, target - t)
            for (_, _, f, r), active in zip(procs, on, strict=True):
                if active:
                    x[f] += float(r) * h
            t += h
            for f, c in limits.items():
                if x[f] >= float(c) - 1e-12:
                    x[f], wraps = 0.0, wraps + 1
        if j is not None:
            on[j] = not on[j]
    return x, wraps


@settings(max_examples=60, deadline=None)
@given(problems())
def test_exact_simulation_matches_euler(problem):
    task, plan = build(*problem)
    report = simulate(task, plan)
    assert report.valid, report.describe()
    approx, wraps = euler(*problem)
    fluents, procs, limits, switches, _ = problem
    max_rate = sum(abs(float(r)) for *_, r in procs)
    tol = (wraps + len(switches) + 2) * max_rate * DT * 2 + 1e-6
    for f in fluents:
        exact = float(report.final_state.values[f])
        diff = (exact - approx[f]) % float(limits[f])
        assert min(diff, float(limits[f]) - diff) <= tol, (f, exact, approx[f])
