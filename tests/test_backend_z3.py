"""The z3 back end keeps its contexts from the cycle collector (``new_context``)."""

from __future__ import annotations

import gc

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
