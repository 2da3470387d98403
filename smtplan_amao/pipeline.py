"""The front end as an explicit pipeline of timed passes: read, parse, ground, fold.

Later passes (encode, solve, decode, validate, write) time themselves with the same
:func:`timed` helper so that ``-v`` can print one line per pass.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from . import ir
from .constants import fold_constants
from .errors import InputError, Position
from .instantiate import instantiate
from .intern import intern_task
from .read_common import Context, Warning_
from .read_domain import read_domain
from .read_problem import read_problem
from .syntax import Domain, Problem

Timings = dict[str, float]


@contextmanager
def timed(timings: Timings | None, name: str) -> Iterator[None]:
    start = time.perf_counter()
    try:
        yield
    finally:
        if timings is not None:
            timings[name] = timings.get(name, 0.0) + time.perf_counter() - start


def read_text(path: str | Path) -> str:
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("file not found", Position(str(path), 0, 0), found=str(path)) from None
    except IsADirectoryError:
        raise InputError("is a directory, not a file", Position(str(path), 0, 0)) from None
    except UnicodeDecodeError as exc:
        raise InputError("file is not UTF-8 text", Position(str(path), 1, exc.start + 1)) from None


def parse_files(
    domain_path: str | Path, problem_path: str | Path, timings: Timings | None = None
) -> tuple[Domain, Problem, Context]:
    with timed(timings, "parse"):
        domain, ctx = read_domain(read_text(domain_path), str(domain_path))
        problem = read_problem(read_text(problem_path), str(problem_path), domain, ctx)
    return domain, problem, ctx


def load_task(
    domain_path: str | Path,
    problem_path: str | Path,
    warnings: list[Warning_] | None = None,
    timings: Timings | None = None,
) -> ir.Task:
    """Parse and ground a domain and problem into the ground IR."""
    domain, problem, ctx = parse_files(domain_path, problem_path, timings)
    with timed(timings, "ground"):
        task = instantiate(domain, problem, Context(("grounding",), ctx.warnings))
    with timed(timings, "fold"):
        task = fold_constants(task)
    with timed(timings, "intern"):
        task = intern_task(task)
    if warnings is not None:
        warnings.extend(ctx.warnings)
    return task


def task_sizes(task: ir.Task) -> dict[str, object]:
    """The counts ``smtplan-amao parse`` prints."""
    return {
        "actions": len(task.actions),
        "processes": len(task.processes),
        "events": len(task.events),
        "boolean_variables": len(task.atoms),
        "numeric_variables": len(task.fluents),
        "flows": task.flow_kind(),
    }


__all__ = ["Context", "load_task", "parse_files", "task_sizes", "timed", "read_text"]
