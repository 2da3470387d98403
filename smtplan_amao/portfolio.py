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

import math
import multiprocessing
import os
import queue as queue_module
import signal
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .encoding_config import EncodingConfig, member_names
from .errors import ExitCode, InputError, SmtplanError
from .lifetime import die_with_parent
from .outcome import Outcome

RANK = {
    "plan": 0,
    "no-plan-in-bound": 1,
    "no-plan-inactive": 2,
    "solver-unknown": 3,
    "out-of-time": 4,
    "out-of-memory": 5,
}
Run = Callable[[EncodingConfig], Outcome]
DEFAULT_ENCODING = "race"  # ``plan`` without ``--encoding`` (encodings/race.toml)


class MemberFailed(SmtplanError):
    """A member ended in an error (the same for every member: input, unsupported...)."""

    def __init__(self, message: str, exit_code: int) -> None:
        super().__init__(message)
        self.exit_code = exit_code


CPU_MAX = Path("/sys/fs/cgroup/cpu.max")  # cgroup v2: "QUOTA PERIOD", or "max PERIOD"


def available_cores() -> int:
    """The cores this process may use: those of its CPU affinity, at most the whole
    cores of its cgroup's CPU quota (a container allowed 1.5 cores of 8 gets 1)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        cores = os.cpu_count() or 1
    try:
        quota, period = CPU_MAX.read_text().split()[:2]
        if quota != "max":
            cores = min(cores, int(quota) // int(period))
    except (OSError, ValueError):  # no cgroup v2 quota readable: the affinity decides
        pass
    return max(1, cores)


def check_size(configs: list[EncodingConfig]) -> None:
    cores = available_cores()
    if len(configs) > cores:
        raise InputError(
            "a portfolio runs one process per preset, at most one per core",
            expected=f"at most {cores} presets",
            found=", ".join(c.name for c in configs),
        )


def members_for(spec: str, cores: int | None = None) -> tuple[list[str], str]:
    """The presets ``--encoding SPEC`` runs on ``cores`` (None: :func:`available_cores`)
    and a warning (or ""): a portfolio named in one word on fewer cores than it has
    members runs its first members, one per core; a list written out by hand is
    checked by :func:`check_size`."""
    cores = available_cores() if cores is None else cores
    names = member_names(spec)
    if "," in spec or len(names) <= cores:
        return names, ""
    kept = names[:cores]
    return (
        kept,
        f"warning: {cores} core(s): portfolio {spec} runs {', '.join(kept)} of {', '.join(names)}",
    )


def plan_portfolio(configs: list[EncodingConfig], run: Run) -> tuple[str, Outcome]:
    """``run`` every preset in its own process; the winner's name and outcome."""
    check_size(configs)
    context = multiprocessing.get_context("fork")  # the ground task is shared, not pickled
    results: Any = context.Queue()
    parent = os.getpid()
    members = [
        context.Process(target=_member, args=(results, k, run, config, parent), daemon=True)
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


def _member(results: Any, k: int, run: Run, config: EncodingConfig, parent: int) -> None:
    die_with_parent(parent)  # a planner killed outright takes its members with it
    try:
        results.put((k, "outcome", run(config)))
    except MemoryError as exc:
        results.put((k, "error", (str(exc) or "out of memory", ExitCode.OUT_OF_MEMORY)))
    except SmtplanError as exc:
        results.put((k, "error", (str(exc), exc.exit_code)))
    except Exception as exc:  # noqa: BLE001 - reported by the parent with its exit code
        results.put((k, "error", (f"{type(exc).__name__}: {exc}", ExitCode.INTERNAL_ERROR)))


def _cover_every_bound(configs: list[EncodingConfig], outcomes: dict[int, Outcome]) -> bool:
    """Do the members that answered "no plan" together check every bound? A member with
    ``bound_stride`` s and ``bound_offset`` o checks the bounds congruent to o modulo s."""
    done = [configs[k] for k, out in outcomes.items() if out.status == "no-plan-in-bound"]
    period = math.lcm(*(c.bound_stride for c in configs))
    return all(any(r % c.bound_stride == c.bound_offset for c in done) for r in range(period))


def _note_deaths(members: list[Any], answers: dict[int, tuple[str, Any]]) -> None:
    for k, member in enumerate(members):
        if k not in answers and not member.is_alive() and member.exitcode is not None:
            if member.exitcode == -signal.SIGXCPU:  # its share of a CPU limit (RLIMIT_CPU)
                answers[k] = ("outcome", Outcome("out-of-time", reason="CPU time limit"))
                continue
            message = f"a portfolio member died (exit code {member.exitcode})"
            answers[k] = ("error", (message, ExitCode.INTERNAL_ERROR))


def _decide(
    configs: list[EncodingConfig], answers: dict[int, tuple[str, Any]]
) -> tuple[str, Outcome]:
    outcomes = {k: v for k, (kind, v) in answers.items() if kind == "outcome"}
    # "no plan" from a share of the bounds says nothing about the bounds of the others
    if outcomes and not _cover_every_bound(configs, outcomes):
        outcomes = {k: v for k, v in outcomes.items() if v.status != "no-plan-in-bound"}
        if not outcomes:
            return configs[0].name, Outcome("out-of-time", reason="no member checked every bound")
    if outcomes:
        k = min(outcomes, key=lambda n: (RANK.get(outcomes[n].status, 9), n))
        if outcomes[k].status == "no-plan-in-bound":  # every share's bounds, in order
            records = [r for out in outcomes.values() for r in out.records]
            outcomes[k].records = sorted(records, key=lambda r: r.bound)
        return configs[k].name, outcomes[k]
    message, code = answers[min(answers)][1]
    raise MemberFailed(message, code)
