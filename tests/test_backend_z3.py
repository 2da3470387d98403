"""The z3 back end: its contexts kept from the cycle collector (``new_context``), its terms."""

from __future__ import annotations

import gc

import z3

from smtplan_amao import backend_z3
from smtplan_amao.backend_z3 import Z3Backend


def _checked() -> Z3Backend:
    b = Z3Backend()
    x = b.real("x")
    b.constrain(b.cmp(">", x, b.num(1)))
    assert b.check([], None) == "sat"
    return b


class _Cycle:
    pass


def test_a_context_is_released_once_nothing_refers_to_it() -> None:
    gc.collect()  # what earlier tests left in cycles
    for _ in range(5):
        _checked()
    _checked()
    assert len(backend_z3._HELD) == 1  # only the last one: the others were unreferenced


def test_a_context_in_cyclic_garbage_outlives_its_objects() -> None:
    cycle = _Cycle()
    cycle.me, cycle.backend = cycle, _checked()
    held = cycle.backend.ctx
    del cycle
    gc.collect()  # finalises the cycle's terms and solver while the context stays held
    assert any(c is held for c in backend_z3._HELD)
    del held
    _checked()
    assert len(backend_z3._HELD) == 1


def test_a_check_that_misses_z3s_own_timeout_is_interrupted() -> None:
    """Some of z3's procedures do not watch its timeout; the watchdog interrupts the
    check a little after it (here z3 never hears of the timeout at all)."""
    b = Z3Backend()
    n = 11  # 11 pigeons, 10 holes: far beyond a second for z3's search
    holes = [[b.boolean(f"p{i}_{j}") for j in range(n - 1)] for i in range(n)]
    for row in holes:
        b.constrain(b.or_(row))
    for j in range(n - 1):
        for i in range(n):
            for k in range(i + 1, n):
                b.constrain(b.or_([b.not_(holes[i][j]), b.not_(holes[k][j])]))
    b.solver.set = lambda *args, **kwargs: None
    assert b.check([], 0.2) == "unknown" and "interrupt" in b.reason
    b.constrain(b.false)
    assert b.check([], None) == "unsat"  # the interrupt is spent: later checks run


def test_an_if_then_else_has_its_branches_sort() -> None:
    b = Z3Backend()
    x, flag = b.real("x"), b.boolean("p")
    number = b.ite(flag, b.add([x, b.num(1)]), b.num(0))
    truth = b.ite(flag, True, b.cmp(">", x, b.num(2)))
    assert isinstance(number, z3.ArithRef) and not isinstance(number, z3.BoolRef)
    assert isinstance(truth, z3.BoolRef)
    b.constrain(b.and_([truth, b.cmp("=", number, b.num(3))]))
    assert b.check([], 10) == "sat" and b.value(x) == 2 and b.value(flag) is True
