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
