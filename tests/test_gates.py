"""The simulator's shortcuts agree with the plain definitions: the Boolean gates of
preconditions, the exact signs that note a reading at zero, and process activity
settled only where the motion can change it."""

from __future__ import annotations

import random
from fractions import Fraction
from pathlib import Path

import pytest

from smtplan_amao import ir
from smtplan_amao.evaluate import State, exact_signs, holds, holds_with
from smtplan_amao.gates import gate, gates_of, open_ops, open_rests, residual
from smtplan_amao.pipeline import load_task
from smtplan_amao.poly import Poly
from smtplan_amao.simstep import MAX_SETTLE, enabled_events, rates_of, right_signs, settle

ROOT = Path(__file__).resolve().parent.parent
A, B = ir.Atom("a"), ir.Atom("b")
X = Poly.var("x")


def test_a_gate_is_the_top_level_atoms() -> None:
    cond = ir.And((A, ir.Not(B), ir.Compare(">", X), ir.Or((B, ir.Atom("c")))))
    assert gate(cond) == (frozenset({"a"}), frozenset({"b"}))
    assert gate(ir.Or((A, B))) == (frozenset(), frozenset())
    assert gate(A) == (frozenset({"a"}), frozenset())


def test_open_operators_keep_their_order() -> None:
    ops = [
        ir.GroundEvent("e1", ir.And((A, B)), ()),
        ir.GroundEvent("e2", ir.Not(A), ()),
        ir.GroundEvent("e3", ir.Compare(">", X), ()),
        ir.GroundEvent("e4", B, ()),
    ]
    names = [e.name for e in open_ops(tuple(ops), frozenset({"b"}))]
    assert names == ["e2", "e3", "e4"]
    assert [e.name for e in open_ops(tuple(ops), frozenset({"a", "b"}))] == ["e1", "e3", "e4"]
    pairs = open_rests(tuple(ops), frozenset({"b"}))  # the same, each with its residual
    assert [(e.name, rest) for e, rest in pairs] == [
        ("e2", None),
        ("e3", ops[2].precondition),
        ("e4", None),
    ]


def _states(task: ir.Task, count: int, seed: int = 3) -> list[State]:
    """Random states of ``task``, with angles often exactly at a threshold."""
    rng = random.Random(seed)
    atoms = sorted(task.atoms)
    out = []
    for _ in range(count):
        true = frozenset(a for a in atoms if rng.random() < 0.3)
        values = {
            f: Fraction(rng.choice([0, 90, 180, 270, 360, rng.randint(0, 360)]))
            for f in task.fluents
        }
        out.append(State(true | task.init_true, {**task.init_values, **values}))
    return out


@pytest.fixture(scope="module")
def mcu() -> ir.Task:
    return load_task(
        ROOT / "domains/mcu-modified.pddl", ROOT / "instances/problems/modified/mcu-1/n04-t2.pddl"
    )


def test_a_closed_gate_means_a_false_precondition(mcu: ir.Task) -> None:
    for state in _states(mcu, 40):
        for ops in (mcu.processes, mcu.events):
            opened = {op.name for op in gates_of(ops).open(state.true)}
            for op in ops:
                if op.name not in opened:
                    assert not holds(op.precondition, state), op.name


def _settle_plain(task: ir.Task, state: State) -> tuple[str, ...] | None:
    """Process activity by the definition: every precondition, every round."""
    exact = exact_signs(state)
    procs = task.processes
    active = tuple(p.name for p in procs if holds_with(p.precondition, state, exact))
    for _ in range(MAX_SETTLE):
        sign_of = right_signs(state, rates_of(task, active), exact)
        now = tuple(p.name for p in procs if holds_with(p.precondition, state, sign_of))
        if now == active:
            return active
        active = now
    return None


def test_settled_activity_is_the_definitions(mcu: ir.Task) -> None:
    moving = 0
    for state in _states(mcu, 60):
        dyn = settle(mcu, state)
        assert (dyn.active if dyn else None) == _settle_plain(mcu, state)
        if dyn is not None and dyn.rates:
            moving += 1
            exact = exact_signs(state)
            right = right_signs(state, dyn.rates, exact)
            plain = [
                e.name
                for e in mcu.events
                if holds_with(e.precondition, state, exact)
                or holds_with(e.precondition, state, right)
            ]
            assert [e.name for e in enabled_events(mcu.events, state, dyn)] == plain
    assert moving > 10  # the states exercise the motion, not only rest


def test_exact_signs_note_a_reading_at_zero() -> None:
    state = State(frozenset({"a"}), {"x": Fraction(0), "y": Fraction(2)})
    signs = exact_signs(state)
    at_zero = ir.And((A, ir.Compare(">=", X)))
    away = ir.And((A, ir.Compare(">", Poly.var("y"))))
    assert signs.holds(away) == (True, False)
    assert signs.holds(at_zero) == (True, True)
    assert signs.holds(ir.And((B, ir.Compare(">=", X)))) == (False, False)  # never read


def test_the_residual_of_an_open_gate_is_read_as_the_whole_condition() -> None:
    rng = random.Random(3)
    atoms = [ir.Atom(f"(p{k})") for k in range(4)]
    leaves = [*atoms, *(ir.Not(a) for a in atoms)]
    leaves += [ir.Compare(op, Poly.var("(x)") - k) for op in ("<", ">=", "=") for k in (0, 1)]
    leaves += [ir.Or((atoms[0], ir.Compare(">", Poly.var("(x)"))))]
    opened = 0
    for _ in range(300):
        cond = ir.And(tuple(rng.sample(leaves, rng.randint(1, 5))))
        true = frozenset(a.name for a in atoms if rng.random() < 0.5)
        state = State(true, {"(x)": Fraction(rng.randint(-1, 2))})
        need, shut = gate(cond)
        if not (need <= true and shut.isdisjoint(true)):
            continue  # a closed gate: the operator is never read
        opened += 1
        rest = residual(cond)
        assert (True if rest is None else holds(rest, state)) is holds(cond, state)
    assert opened > 50
    assert residual(ir.And((atoms[0], ir.Not(atoms[1])))) is None
