"""Iterative deepening over the number of happenings.

One encoder grows layer by layer; at bound ``n`` the solver is asked for the goal under
the assumption ``end_n``. With ``incremental`` the same solver keeps every layer;
otherwise a fresh solver receives the whole formula at each bound.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .encode_happening import HappeningEncoder

NO_FLOW = ("none", "constant")  # motion linear in time: a linear formula


@dataclass
class BoundRecord:
    bound: int
    result: str  # sat, unsat, unknown
    encode_s: float
    solve_s: float
    variables: int = 0
    assertions: int = 0


@dataclass
class SearchResult:
    status: str  # sat, unsat (no plan within bound-max), unknown (out of time)
    bound: int | None
    records: list[BoundRecord] = field(default_factory=list)


def deepen(
    enc: HappeningEncoder,
    bounds: range,
    deadline: float | None,
    emit_dir: Path | None = None,
    on_bound: Callable[[BoundRecord], None] | None = None,
    measure: bool = False,
) -> SearchResult:
    """Check bounds in order; the first satisfiable one wins (its model stays loaded)."""
    result = SearchResult("unsat", None)
    for n in bounds:
        start = time.perf_counter()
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
        encoded = time.perf_counter()
        if deadline is not None and time.time() >= deadline:
            enc.b.reason = "time limit reached while encoding"
            result.status = "unknown"
            return result
        previous = result.records[-1].solve_s if result.records else None
        answer = check_with_restarts(enc, lit, deadline, previous)
        record = BoundRecord(n, answer, encoded - start, time.perf_counter() - encoded)
        if measure:
            record.variables, record.assertions = enc.b.size()
        result.records.append(record)
        if on_bound is not None:
            on_bound(record)
        if answer != "unsat":
            result.status, result.bound = answer, n
            return result
    return result


def remaining(deadline: float | None) -> float | None:
    """Seconds left before ``deadline`` (at least 1 ms), or None without one."""
    return None if deadline is None else max(0.001, deadline - time.time())


def _restarting(enc: HappeningEncoder) -> bool:
    """Restarts pay on nonlinear formulas (motion not linear in time), whose solving
    times are heavy-tailed; on linear ones they cost more than they save."""
    mode = enc.config.restarts
    return mode == "always" or (mode == "nonlinear" and enc.task.flow_kind() not in NO_FLOW)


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
    if base <= 0 or not getattr(b, "can_reseed", False) or not _restarting(enc):
        return b.check([lit], remaining(deadline))
    base = max(base, enc.config.restart_scale * (previous_s or 0.0))
    budget, seed = base, 0
    while True:
        left = remaining(deadline)
        answer = b.check([lit], budget if left is None else min(budget, left))
        timed_out = answer == "unknown" and any(w in b.reason for w in ("timeout", "canceled"))
        if not timed_out or (left is not None and left <= budget):
            return answer
        seed, budget = seed + 1, budget * 2
        b.reseed(seed)
