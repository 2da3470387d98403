"""A portfolio of encoding presets: one process per preset, the first plan wins.

The presets are complementary (``wrap-in-interval`` needs fewer happenings where angles
wrap, the default is lighter where they do not), so on a machine with a core per preset
the portfolio answers as fast as the better of them. Every member validates its own plan
before it reports; the others are then stopped. Without a plan, the member whose answer
says most decides (no plan within the bound, then the solver giving up, out of time, out
of memory). CPU time is the sum over the members: a CPU-limited study counts all of it,
but a per-process CPU limit (``RLIMIT_CPU``, inherited) binds each member on its own.
"""

from __future__ import annotations

import multiprocessing
import os
import queue as queue_module
from collections.abc import Callable
from typing import Any

from .encoding_config import EncodingConfig
from .errors import ExitCode, InputError, SmtplanError
from .planner import Outcome

RANK = {"plan": 0, "no-plan-in-bound": 1, "solver-unknown": 2, "out-of-time": 3, "out-of-memory": 4}
Run = Callable[[EncodingConfig], Outcome]


class MemberFailed(SmtplanError):
    """A member ended in an error (the same for every member: input, unsupported...)."""

    def __init__(self, message: str, exit_code: int) -> None:
        super().__init__(message)
        self.exit_code = exit_code


def check_size(configs: list[EncodingConfig]) -> None:
    cores = os.cpu_count() or 1
    if len(configs) > cores:
        raise InputError(
            "a portfolio runs one process per preset, at most one per core",
            expected=f"at most {cores} presets",
            found=", ".join(c.name for c in configs),
        )


def plan_portfolio(configs: list[EncodingConfig], run: Run) -> tuple[str, Outcome]:
    """``run`` every preset in its own process; the winner's name and outcome."""
    check_size(configs)
    context = multiprocessing.get_context("fork")  # the ground task is shared, not pickled
    results: Any = context.Queue()
    members = [
        context.Process(target=_member, args=(results, k, run, config), daemon=True)
        for k, config in enumerate(configs)
    ]
    for member in members:
        member.start()
    answers: dict[int, tuple[str, Any]] = {}
    try:
        while len(answers) < len(members):
            try:
                k, kind, value = results.get(timeout=0.2)
            except queue_module.Empty:
                _note_deaths(members, answers)
                continue
            answers[k] = (kind, value)
            if kind == "outcome" and value.status == "plan":
                break
    finally:
        for member in members:
            if member.is_alive():
                member.kill()
            member.join()
    return _decide(configs, answers)


def _member(results: Any, k: int, run: Run, config: EncodingConfig) -> None:
    try:
        results.put((k, "outcome", run(config)))
    except MemoryError as exc:
        results.put((k, "error", (str(exc) or "out of memory", ExitCode.OUT_OF_MEMORY)))
    except SmtplanError as exc:
        results.put((k, "error", (str(exc), exc.exit_code)))
    except Exception as exc:  # noqa: BLE001 - reported by the parent with its exit code
        results.put((k, "error", (f"{type(exc).__name__}: {exc}", ExitCode.INTERNAL_ERROR)))


def _note_deaths(members: list[Any], answers: dict[int, tuple[str, Any]]) -> None:
    for k, member in enumerate(members):
        if k not in answers and not member.is_alive() and member.exitcode is not None:
            message = f"a portfolio member died (exit code {member.exitcode})"
            answers[k] = ("error", (message, ExitCode.INTERNAL_ERROR))


def _decide(
    configs: list[EncodingConfig], answers: dict[int, tuple[str, Any]]
) -> tuple[str, Outcome]:
    outcomes = {k: v for k, (kind, v) in answers.items() if kind == "outcome"}
    if outcomes:
        k = min(outcomes, key=lambda n: (RANK.get(outcomes[n].status, 9), n))
        return configs[k].name, outcomes[k]
    message, code = answers[min(answers)][1]
    raise MemberFailed(message, code)
