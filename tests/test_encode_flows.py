"""The encoder's closed-form flows: Taylor series along the vector field, memoised on
the entries of the field that a polynomial's motion reads."""

from __future__ import annotations

from fractions import Fraction

from smtplan_amao.encode_flows import TAU, trajectory
from smtplan_amao.poly import Poly

X, V, Y = "(angle)", "(speed)", "(other)"
ACT_P, ACT_Q = Poly.var("@act:(p)"), Poly.var("@act:(q)")


def test_a_chained_flow_is_a_quadratic_of_the_duration() -> None:
    field = {X: ACT_P * Poly.var(V), V: ACT_P * 2}
    tau = Poly.var(TAU)
    want = Poly.var(X) + ACT_P * Poly.var(V) * tau + ACT_P * tau * tau
    assert trajectory(Poly.var(X), field, 3) == want


def test_the_memo_follows_the_entries_the_motion_reads() -> None:
    # the same rates of X and V in two fields (as in two searches' cones): one result
    first = trajectory(Poly.var(X), {X: ACT_P * Poly.var(V), V: ACT_P * 3}, 3)
    second = trajectory(Poly.var(X), {X: ACT_P * Poly.var(V), V: ACT_P * 3, Y: ACT_Q}, 3)
    assert second is first
    # another rate of V, which X's motion reads through its speed: another trajectory
    faster = trajectory(Poly.var(X), {X: ACT_P * Poly.var(V), V: ACT_P * 5}, 3)
    assert faster != first
    assert faster.terms[(("@act:(p)", 1), (TAU, 2))] == Fraction(5, 2)


def test_the_field_sums_every_process_rate_on_a_fluent() -> None:
    """Many processes move one fluent (the last link of 32): their guarded terms are
    summed once; a process whose rates on a fluent cancel adds nothing to it."""
    from smtplan_amao import ir
    from smtplan_amao.encode_flows import vector_field

    def proc(name: str, *rates: tuple[str, Poly]) -> ir.GroundProcess:
        terms = tuple(ir.RateTerm(f, r) for f, r in rates)
        return ir.GroundProcess(name, ir.TRUE, terms, ())

    movers = [proc(f"(p{n})", (X, Poly.const(n + 1))) for n in range(40)]
    still = proc("(q)", (Y, Poly.const(2)), (Y, Poly.const(-2)))
    field = vector_field((*movers, still, proc("(r)", (V, Poly.var(X)))))
    want = Poly()
    for n in range(40):
        want = want + Poly.var(f"@act:(p{n})") * (n + 1)
    assert field[X] == want
    assert Y not in field
    assert field[V] == Poly.var("@act:(r)") * Poly.var(X)
