"""The machine and the software a study ran on, for its ``.meta.json``."""

from __future__ import annotations

import datetime
import os
import platform
from typing import Any


def machine() -> dict[str, Any]:
    return {
        "host": platform.node(),
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "versions": versions(),
        "started": now(),
    }


VERSIONED = ("smtplan-amao", "z3-solver", "sympy", "pysmt")  # what decides the runs


def versions() -> dict[str, str | None]:
    """The installed versions of what decides a run's outcome (a new z3 changes models,
    and so an agenda's every later search); None for a package not installed."""
    from importlib import metadata

    found: dict[str, str | None] = {}
    for dist in VERSIONED:
        try:
            found[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            found[dist] = None
    return found


def now() -> str:
    """The time in UTC, to the second (ISO 8601)."""
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
