"""Child processes that do not outlive the planner, nor its CPU time limit.

A planner killed outright (SIGKILL from a benchmark's or a user's time limit, a
portfolio stopping a member that lost) runs no ``atexit``: its portfolio members and
their solver processes would go on searching, minutes or for ever. On Linux a child
asks to be killed with its parent (``PR_SET_PDEATHSIG``).

A CPU time limit (``RLIMIT_CPU``: ``ulimit -t``, a benchmark's limit) binds each
process on its own, and a solver process starts with the whole of it again: a planner
that waits for one Yices process after another would escape its limit. A solver process
is given only what the planner's process has left (its own time and that of the solver
processes it has already reaped)."""

from __future__ import annotations

import ctypes
import math
import os
import resource
import signal
import sys
from collections.abc import Callable

PR_SET_PDEATHSIG = 1
LEAST_SOLVER_S = 1  # CPU seconds below which no solver process is worth starting


def die_with_parent(parent: int | None = None) -> None:
    """In a child process: be killed when the process that started it dies. With
    ``parent`` (its pid, read before the fork), a parent already gone ends the child at
    once (it died before the request was made)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):  # no such call here: atexit reapers only
        return
    if parent is not None and os.getppid() != parent:
        os._exit(1)


def cpu_left() -> float | None:
    """Seconds of CPU time this process has left under its ``RLIMIT_CPU``, counting the
    children it has reaped; None without a limit."""
    soft, _ = resource.getrlimit(resource.RLIMIT_CPU)
    if soft == resource.RLIM_INFINITY:
        return None
    used = 0.0
    for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN):
        usage = resource.getrusage(who)
        used += usage.ru_utime + usage.ru_stime
    return soft - used


def solver_child(seconds: float | None) -> Callable[[], None]:
    """The ``preexec_fn`` of a solver process: killed with the planner, and at most
    ``seconds`` of CPU time (SIGXCPU then, SIGKILL two seconds later)."""

    def setup() -> None:
        die_with_parent()
        if seconds is not None:
            soft = max(LEAST_SOLVER_S, math.ceil(seconds))
            _, hard = resource.getrlimit(resource.RLIMIT_CPU)
            top = soft + 2 if hard == resource.RLIM_INFINITY else min(hard, soft + 2)
            resource.setrlimit(resource.RLIMIT_CPU, (min(soft, top), top))

    return setup


CPU_MARGIN_S = 1.0  # kept back from a CPU limit for the plan's last validation and output


def within_cpu_limit(seconds: float | None) -> float | None:
    """A search's time: ``seconds`` of wall clock (None: no limit), cut to the CPU time
    this process has left (less :data:`CPU_MARGIN_S`) under a CPU limit. Killed by
    SIGXCPU, a planner reports nothing; told, a goal agenda shares the time among its
    searches, widens its bounds within it, and ends out of time with its own exit code."""
    cpu = cpu_left()
    if cpu is None:
        return seconds
    cpu = max(0.001, cpu - CPU_MARGIN_S)
    return cpu if seconds is None else min(seconds, cpu)
