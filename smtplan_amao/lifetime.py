"""Child processes that do not outlive the planner.

A planner killed outright (SIGKILL from a benchmark's or a user's time limit, a
portfolio stopping a member that lost) runs no ``atexit``: its portfolio members and
their solver processes would go on searching, minutes or for ever. On Linux a child
asks to be killed with its parent (``PR_SET_PDEATHSIG``)."""

from __future__ import annotations

import ctypes
import os
import signal
import sys

PR_SET_PDEATHSIG = 1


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
