"""Memos keyed by an argument's identity.

The ground task's conditions, effects and operators are immutable and shared: by every
search of a goal agenda (each a copy of the task with another start and goal), every
level of a cascade and every step of a simulation. What is derived from one of them
(the names it reads, a compiled test) is computed once per object. Keyed by ``id``, not
by value: hashing a deep condition tree costs as much as the walk it would save. The
object is kept in the table beside its answer, so that its id cannot be reused.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, TypeVar

R = TypeVar("R")


def by_identity(size: int = 1 << 16) -> Callable[[Callable[[Any], R]], Callable[[Any], R]]:
    """A memo of a one-argument function on its argument's identity (at most ``size``
    entries, cleared when full). The answers are shared: callers must not change them."""

    def wrap(fn: Callable[[Any], R]) -> Callable[[Any], R]:
        table: dict[int, tuple[Any, R]] = {}

        @functools.wraps(fn)
        def memo(arg: Any) -> R:
            found = table.get(id(arg))
            if found is not None and found[0] is arg:
                return found[1]
            out = fn(arg)
            if len(table) >= size:
                table.clear()
            table[id(arg)] = (arg, out)
            return out

        return memo

    return wrap
