"""Iterative deepening over the number of happenings.

One encoder grows layer by layer; at bound ``n`` the solver is asked for the goal under
the assumption ``end_n``. With ``incremental`` the same solver keeps every layer;
otherwise a fresh solver receives the whole formula at each bound. With ``lookahead``
the bounds are checked in time slices (:func:`deepen`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .encode_happening import HappeningEncoder


@dataclass
class BoundRecord:
    bound: int
    result: str  # sat, unsat, unknown
    encode_s: float
    solve_s: float
    variables: int = 0
    assertions: int = 0
    search: int = 0  # the goal agenda's search it belongs to (1, 2, ...); 0: no agenda


@dataclass
class SearchResult:
    status: str  # sat, unsat (no plan within bound-max), unknown (out of time)
    bound: int | None
    records: list[BoundRecord] = field(default_factory=list)
    open_below: list[int] = field(default_factory=list)  # bounds under ``bound`` not refuted


def deepen(
    enc: HappeningEncoder,
    bounds: Sequence[int],
    deadline: float | None,
    emit_dir: Path | None = None,
    on_bound: Callable[[BoundRecord], None] | None = None,
    measure: bool = False,
) -> SearchResult:
    """Check bounds in order; the first satisfiable one wins (its model stays loaded).

    With ``lookahead`` (satisficing), the lowest open bound and the ``lookahead`` bounds
    above it take turns, lowest first, each check limited to that bound's time slice
    (``lookahead_base_s``, doubled after each of its time-outs); a refuted bound leaves
    the window, an open one keeps its place and its next check starts afresh (the solver
    keeps what it learnt). Refuting a bound often costs far more than satisfying the
    next (the reason for Rintanen's schedules), but the reported bound need not be the
    least: the bounds below it that no check refuted are ``open_below``."""
    result = SearchResult("unsat", None)
    todo, records, slices = list(bounds), {}, {}
    while todo:
        for n in todo[: enc.config.lookahead + 1]:
            start = time.perf_counter()
            lit = _prepare(enc, n, emit_dir if n not in records else None)
            encoded = time.perf_counter()
            if _out_of_time(enc, deadline):
                result.status = "unknown"
                result.records += [r for m, r in records.items() if m in todo and m != n]
                return result
            answer = _check(enc, n, lit, deadline, slices, result)
            record = records.setdefault(n, BoundRecord(n, answer, 0.0, 0.0))
            record.result = answer
            record.encode_s += encoded - start
            record.solve_s += time.perf_counter() - encoded
            if n in slices and answer == "unknown" and _timed_out(enc):
                if not _out_of_time(enc, deadline):
                    slices[n] *= 2  # its turn again after the others'
                    continue
            _finish(enc, record, result, on_bound, measure)
            if answer == "unsat":
                todo.remove(n)
                continue
            result.status, result.bound = answer, n
            result.open_below = [m for m in todo if m < n]
            return result
    return result


def _check(
    enc: HappeningEncoder,
    n: int,
    lit: object,
    deadline: float | None,
    slices: dict[int, float],
    result: SearchResult,
) -> str:
    """One check of bound ``n``: within its time slice with ``lookahead``, else until an
    answer or the deadline (with restarts)."""
    if not enc.config.lookahead:
        previous = result.records[-1].solve_s if result.records else None
        return check_with_restarts(enc, lit, deadline, previous)
    budget = slices.setdefault(n, enc.config.lookahead_base_s)
    left = remaining(deadline)
    return enc.b.check([lit], budget if left is None else min(budget, left))


def _prepare(enc: HappeningEncoder, n: int, emit_dir: Path | None) -> object:
    """Layers up to bound ``n``, the solver ready, the SMT-LIB2 written: the goal literal."""
    while len(enc.happenings) <= n:
        enc.extend()
    lit = enc.end_literal(n)
    if not enc.config.incremental:
        enc.b.reset()
        for term in enc.constraints:
            enc.b.constrain(term)
    if emit_dir is not None:
        emit_dir.mkdir(parents=True, exist_ok=True)
        (emit_dir / f"bound-{n:03d}.smt2").write_text(enc.b.to_smt2([lit]))
    return lit


def _out_of_time(enc: HappeningEncoder, deadline: float | None) -> bool:
    if deadline is not None and time.time() >= deadline:
        enc.b.reason = enc.b.reason or "time limit reached while encoding"
        return True
    return False


def _timed_out(enc: HappeningEncoder) -> bool:
    return any(w in (enc.b.reason or "") for w in ("timeout", "canceled"))


def _finish(
    enc: HappeningEncoder,
    record: BoundRecord,
    result: SearchResult,
    on_bound: Callable[[BoundRecord], None] | None,
    measure: bool,
) -> None:
    if measure:
        record.variables, record.assertions = enc.b.size()
    result.records.append(record)
    if on_bound is not None:
        on_bound(record)


def remaining(deadline: float | None) -> float | None:
    """Seconds left before ``deadline`` (at least 1 ms), or None without one."""
    return None if deadline is None else max(0.001, deadline - time.time())


def _restarting(enc: HappeningEncoder) -> bool:
    """Restarts pay on nonlinear formulas (motion not linear in time), whose solving
    times are heavy-tailed; on linear ones they cost more than they save."""
    mode = enc.config.restarts
    return mode == "always" or (mode == "nonlinear" and not enc.task.motion_is_linear())


def check_with_restarts(
    enc: HappeningEncoder, lit: object, deadline: float | None, previous_s: float | None = None
) -> str:
    """One check; with restarts a sequence of checks of 1, 2, 4, ... times a first
    budget, each by a fresh solver with a new random seed, until an answer or the
    deadline (restarts cut the heavy tail of the solver's run times). The first budget
    is ``restart_base_s``, or ``restart_scale`` times the previous bound's solving time
    when that is longer: a bound typically costs a few times the one before, and a
    restart before that throws the work away."""
    b, base = enc.b, enc.config.restart_base_s
    if base <= 0 or not b.can_reseed or not _restarting(enc):
        return b.check([lit], remaining(deadline))
    base = max(base, enc.config.restart_scale * (previous_s or 0.0))
    budget, seed = base, enc.config.random_seed
    while True:
        left = remaining(deadline)
        answer = b.check([lit], budget if left is None else min(budget, left))
        timed_out = answer == "unknown" and _timed_out(enc)
        if not timed_out or (left is not None and left <= budget):
            return answer
        seed, budget = seed + 1, budget * 2
        b.reseed(seed)
