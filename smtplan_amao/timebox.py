"""A time box around a pure-Python pass that may not watch the clock itself.

Exact validation of a plan with events at irrational instants can take many seconds in
sympy, and an optional pass (trimming a plan already validated) must not lose the plan
it improves by running past the run's deadline. :func:`timebox` interrupts its block
with :class:`Expired` after the given seconds, from an interval timer, and gives any
outer timer (the ``--time-limit`` alarm of ``plan``) back what is left of it.
"""

from __future__ import annotations

import ctypes
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

# Python ignores an exception raised in a ``__del__`` (z3 frees its solvers there): the
# alarm repeats at this interval until the block has left, so one swallowed is no loss
REPEAT_S = 0.1


class Expired(Exception):
    """The time box ran out before its block finished."""


@contextmanager
def timebox(
    seconds: float | None, expired: Callable[[], BaseException] = Expired
) -> Iterator[None]:
    """Run the block for at most ``seconds`` (None: no limit), then raise ``expired()``.
    Off the main thread, where signals cannot be used, the block runs unboxed."""
    if seconds is None or threading.current_thread() is not threading.main_thread():
        yield
        return
    if seconds <= 0:
        raise expired()

    fired: list[bool] = []

    def expire(signum: int, frame: Any) -> None:
        fired.append(True)
        raise expired()

    began = time.monotonic()
    previous = signal.signal(signal.SIGALRM, expire)
    # an outer box's alarm repeats too: it is given back with its interval
    outer_left, outer_repeat = signal.setitimer(signal.ITIMER_REAL, seconds, REPEAT_S)
    if outer_left and outer_left <= seconds:  # the outer alarm comes first: keep it
        signal.setitimer(signal.ITIMER_REAL, outer_left, outer_repeat)
        signal.signal(signal.SIGALRM, previous)
        previous = None
    try:
        yield
    except ctypes.ArgumentError as exc:  # raised while ctypes converted an argument (a
        if not fired:  # z3 call): it wraps the exception, which is ours
            raise
        raise expired() from exc
    finally:
        if previous is not None:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
            if outer_left:
                left = outer_left - (time.monotonic() - began)
                signal.setitimer(signal.ITIMER_REAL, max(left, 1e-3), outer_repeat)
