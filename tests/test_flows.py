"""Closed-form integration by Lie series."""

from fractions import Fraction

import pytest

from smtplan_amao import ir
from smtplan_amao.errors import UnsupportedFeature
from smtplan_amao.flows import active_rates, advance, along, lie_series, trajectories
from smtplan_amao.poly import Poly

F = Fraction
X, V, A = "(angle)", "(speed)", "(acc)"


def proc(name, *terms):
    return ir.GroundProcess(name, ir.TRUE, tuple(ir.RateTerm(f, r) for f, r in terms))


def test_rates_of_two_processes_add():
    rates = active_rates([proc("(p)", (X, Poly.const(1))), proc("(q)", (X, Poly.const(2)))])
    assert rates == {X: Poly.const(3)}


def test_cancelling_rates_drop_out():
    rates = active_rates([proc("(p)", (X, Poly.const(1))), proc("(q)", (X, Poly.const(-1)))])
    assert rates == {}


def test_constant_rate_is_linear_motion():
    traj = trajectories({X: Poly.const(F(1, 2))}, {X: F(10)})
    assert traj[X].coeffs == [F(10), F(1, 2)]


def test_chained_flow_gives_quadratic_then_cubic():
    rates = {X: Poly.var(V), V: Poly.var(A)}
    traj = trajectories(rates, {X: F(1), V: F(2), A: F(3)})
    assert traj[X].coeffs == [F(1), F(2), F(3, 2)]
    assert traj[V].coeffs == [F(2), F(3)]
    jerk = {**rates, A: Poly.const(6)}
    assert trajectories(jerk, {X: F(0), V: F(0), A: F(0)})[X].coeffs == [0, 0, 0, F(1)]


def test_lie_series_terms():
    assert lie_series(X, {X: Poly.var(V), V: Poly.const(2)}) == [
        Poly.var(X),
        Poly.var(V),
        Poly.const(2),
    ]


def test_exponential_flow_is_unsupported_and_named():
    with pytest.raises(UnsupportedFeature, match=r"flow of \(angle\)") as info:
        trajectories({X: Poly.var(X)}, {X: F(1)})
    assert "d(angle)/dt = (angle)" in str(info.value)


def test_along_and_advance():
    traj = trajectories({X: Poly.var(V), V: Poly.const(-2)}, {X: F(0), V: F(4)})
    height = along(Poly.var(X) - 3, traj, {X: F(0), V: F(4)})
    assert height.coeffs == [F(-3), F(4), F(-1)]
    assert advance(traj, {X: F(0), V: F(4), A: F(9)}, F(1)) == {X: F(3), V: F(2), A: F(9)}


def test_a_linear_threshold_along_the_motion_is_the_general_evaluation() -> None:
    import random
    from fractions import Fraction as F

    from smtplan_amao.flows import UPoly, along
    from smtplan_amao.poly import Poly

    def monomial_by_monomial(poly: Poly, lookup) -> UPoly:  # the definition, no fast path
        total = UPoly([F(0)])
        for mono, c in poly.terms.items():
            term = UPoly([c])
            for var, exp in mono:
                term = term * UPoly.lift(lookup(var)) ** exp
            total = total + term
        return total

    rng = random.Random(5)
    traj = {"x": UPoly([F(3), F(-1, 2)]), "y": UPoly([F(1), F(2), F(1, 3)])}
    values = {"x": F(3), "y": F(1), "z": F(7, 2)}
    for _ in range(50):
        names = rng.sample(["x", "y", "z"], rng.randint(1, 3))
        poly = Poly.const(F(rng.randint(-9, 9), rng.randint(1, 4)))
        for name in names:
            poly = poly + Poly.var(name) * F(rng.randint(-5, 5), rng.randint(1, 3))
        assert poly.linear_form() is not None
        general = monomial_by_monomial(poly, lambda n: traj[n] if n in traj else values[n])
        assert along(poly, traj, values).coeffs == general.coeffs
    assert (Poly.var("x") * Poly.var("y")).linear_form() is None
