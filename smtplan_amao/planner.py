"""The planner as a function: encode, deepen, decode, validate (and optionally optimise).

:func:`plan_task` is what ``smtplan-amao plan`` and the benchmarks call. Its outcome
carries a status that maps one-to-one onto the documented exit codes.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from . import ir
from .agenda import Bounds, run_agenda
from .agenda_race import race_search
from .backend_registry import make_backend
from .decode import NoRationalSchedule, RejectedModel, block_pattern, decode, tidy_times
from .deepen import BoundRecord, deepen, remaining
from .encode_activity import settle_from_exact
from .encode_flows import ACT
from .encode_happening import HappeningEncoder
from .encoding_config import EncodingConfig
from .goal_reach import unreachable_goal
from .outcome import STATUS_CODES, Outcome
from .plan import Plan
from .plan_optimize import (
    deadline_for,
    describe,
    improve,
    metric_fluents,
    short_deadline,
    target_of,
)
from .plan_trim import trim_plan
from .timebox import timebox
from .validate import ValidationReport, validate

AGENDA_TIDY_S = 1.0  # the longest tidying of a goal agenda's joined plan (three
# validations' time instead tidied no plan of 24-32 links: their roundings fail the goal)
STAGE_TIDY_S = 0.5  # ... and of each of its searches' plans: a few steps, from the
# search's own start (tidy stages make a tidy joined plan, which needs no pass of its own)
STAGE_GRACE = 1.25  # a search of the agenda is stopped at this many times its share of
# the time (and STAGE_GRACE_S more): the solver keeps to the share, but the validation of
# a model's plan with events at irrational instants is sympy arithmetic that can run for
# minutes (Modified MCUA 0.1 n12-t4: a search's plan of bound 2 validated for the whole
# 300 s); stopped, its group waits behind the others as after any time-out
STAGE_GRACE_S = 1.0
__all__ = ["STATUS_CODES", "Outcome", "plan_task"]  # Outcome lives in .outcome


def plan_task(
    task: ir.Task,
    config: EncodingConfig,
    backend: str | None = None,
    bounds: range = range(0, 31),
    time_limit: float | None = None,
    emit_dir: Path | None = None,
    optimize: bool | str = False,
    on_bound: Any = None,
    measure: bool = False,
    stage: bool = False,
    accept: Any = None,
) -> Outcome:
    """Deepen, decode and validate; see :func:`_plan_task`. The validator simulates the
    whole task, the cone of influence only what reaches the goal: when a part the cone
    dropped (a process that chatters or an event that livelocks off the goal's path)
    made the validator reject every model, the search starts again with all of it.
    ``backend``: the solver by name; None: the preset's (``backend``), else z3; the
    preset's ``nonlinear`` switches replace the others when ``task``'s motion is not
    linear in time."""
    config = config.for_task(task)
    backend = backend or config.backend or "z3"
    share = bounds[config.bound_offset :: config.bound_stride]  # all of them by default
    search = Search(backend, share, emit_dir, optimize, on_bound, measure, stage, accept)
    out = _plan_search(task, config, search, time_limit)
    out.backend = backend
    return out


def _plan_search(
    task: ir.Task, config: EncodingConfig, search: Search, time_limit: float | None
) -> Outcome:
    """The goal agenda where the preset asks for it, else (or when it fails) the
    complete search; the latter again without the cone of influence if needed."""
    deadline = None if time_limit is None else time.time() + time_limit
    if config.goal_agenda and target_of(search.optimize, task) is None and search.emit_dir is None:
        reached = _plan_agenda(task, config, search, deadline)
        if reached is not None:
            return reached
    try:  # the complete search, in the time left
        return _plan_task(task, config, search, _time_left(deadline))
    except RejectedModel as exc:
        if not exc.cone_dropped:
            raise
        left = _time_left(deadline)
        out = _plan_task(task, replace(config, cone_of_influence=False), search, left)
        out.cone_rejected = len(exc.rejected)
        return out


class _SearchOverran(Exception):
    """An agenda search's time box, or a search's setup, ran out (not :class:`Expired`,
    which the boxes of the passes inside it catch as their own)."""


def _time_left(deadline: float | None) -> float | None:
    """Seconds to ``deadline`` (``time.time()``, none left: 0), or None without one."""
    return None if deadline is None else max(0.0, deadline - time.time())


def _plan_agenda(
    task: ir.Task, config: EncodingConfig, search: Search, deadline: float | None
) -> Outcome | None:
    """The goal agenda's plan (:mod:`agenda`), each search's part trimmed for at most
    ``agenda_trim_s``, the whole validated and tidied; None if it fails."""
    waits = min(config.wait_points, config.agenda_wait_points)
    budget = min(config.wait_budget_s, config.agenda_wait_s)  # MCUA: sympy's exact roots
    each = replace(config, goal_agenda=False, wait_points=waits, wait_budget_s=budget)
    b = search.bounds
    first = config.agenda_first_bound  # the searches' top bound, raised one at a time
    tops = range(config.agenda_bound if first < 0 else first, config.agenda_bound + 1)

    searches = [0]

    def labelled(record: BoundRecord) -> None:  # which search a bound belongs to
        record.search = searches[0]
        if search.on_bound is not None:
            search.on_bound(record)

    def stage(part: ir.Task, limit: float | None, accept: Any, bounds: Bounds) -> Outcome:
        least, top = bounds
        most = config.agenda_bound if top is None else top
        cap = range(b.start, min(b.stop, most + 1), b.step)
        cap = cap[sum(1 for n in cap if n < least) :]  # below ``least``: proved without a plan
        if not cap:
            return Outcome("no-plan-in-bound")
        searches[0] += 1
        accept = accept if config.agenda_rational_ends else None

        def one(seeded: EncodingConfig) -> Outcome:
            box = None if limit is None else limit * STAGE_GRACE + STAGE_GRACE_S
            if deadline is not None:  # the grace ends at the run's deadline (under a CPU
                box = min(box or math.inf, _time_left(deadline))  # limit: before SIGXCPU)
            try:
                with timebox(box, _SearchOverran):
                    return plan_task(
                        part,
                        seeded,
                        search.backend,
                        cap,
                        limit,
                        on_bound=labelled,
                        measure=search.measure,
                        stage=True,
                        accept=accept,
                    )
            except (RejectedModel, NoRationalSchedule) as exc:
                return Outcome("solver-unknown", reason=str(exc))
            except _SearchOverran:
                return Outcome("out-of-time", reason=f"the search ran past {box:.1f} s")

        return race_search(each, search.backend, one)

    stages, plan = run_agenda(task, stage, lambda: _time_left(deadline), tops, config.agenda_hold)
    if plan is None or (report := validate(task, plan)).failure is not None:
        return None
    out = Outcome("plan", sum(s.bound or 0 for s in stages), plan, report)
    out.records = [r for s in stages for r in s.records]
    for s in stages:
        for phase, seconds in s.timings.items():
            out.timings[phase] = out.timings.get(phase, 0.0) + seconds
    out.reason = f"goal agenda: {len(stages)} searches"
    start = time.perf_counter()  # the searches' times were left as the models gave them
    until = time.time() + AGENDA_TIDY_S
    until = until if deadline is None else min(until, deadline)  # the plan is kept
    out.plan, out.report = tidy_times(task, out.plan, out.report, deadline=until)
    out.timings["tidy"] = time.perf_counter() - start
    return out


@dataclass(frozen=True)
class Search:
    """How a search runs: the arguments of :func:`plan_task` besides task and time."""

    backend: str
    bounds: range
    emit_dir: Path | None
    optimize: bool | str
    on_bound: Any
    measure: bool
    stage: bool = False  # a goal agenda's search: no reachability analysis, a short
    # tidying, trimmed at rest on its own task (``agenda_trim_s``)
    accept: Any = None  # ... whose plan must pass ``accept(plan, report)`` (the next
    # search must be able to start after it): a model whose plan does not is excluded


def _plan_task(
    task: ir.Task, config: EncodingConfig, search: Search, time_limit: float | None
) -> Outcome:
    began = time.time()
    deadline = None if time_limit is None else began + time_limit
    start = time.perf_counter()
    why = None if search.stage else unreachable_goal(task, config.max_taylor_degree)
    if why is not None:  # no bound can help: say so rather than search them all
        setup = {"setup": time.perf_counter() - start}
        return Outcome("no-plan-in-bound", reason=why, timings=setup)
    target = target_of(search.optimize, task)
    # ``auto`` never enlarges the search's formula: a metric outside the goal's cone of
    # influence is then left alone; ``metric`` keeps its fluents in the encoding
    also = metric_fluents(target) if search.optimize != "auto" else frozenset()
    try:  # the setup simulates the empty plan (waiting points): within the deadline too
        enc = _encoder(task, config, search, also, seconds=_time_left(deadline))
    except _SearchOverran:
        setup = {"setup": time.perf_counter() - start}
        return Outcome("out-of-time", reason="the time limit passed in the setup", timings=setup)
    if target is not None and not metric_fluents(target) <= set(enc.task.fluents):
        target = None
    out = Outcome("no-plan-in-bound", timings={"setup": time.perf_counter() - start})
    if enc.waits:  # part of the setup: the empty plan simulated for ``wait_points``
        out.timings["wait points"] = enc.wait_s
    out.waiting_points = len(enc.waits)
    decoded, todo = None, search.bounds
    while decoded is None:
        result = deepen(enc, todo, deadline, search.emit_dir, search.on_bound, search.measure)
        out.records += result.records
        out.timings["encode"] = sum(r.encode_s for r in out.records)
        out.timings["solve"] = sum(r.solve_s for r in out.records)
        if result.status == "unknown":
            out.status, out.reason = _unknown_status(enc, deadline)
            return out
        if result.status != "sat" or result.bound is None:
            if out.rejected:  # not "no plan": the encoding met one of its approximations
                exc = RejectedModel(
                    f"{len(out.rejected)} model(s) rejected; the last:\n" + out.rejected[-1]
                )
                exc.rejected, exc.cone_dropped = out.rejected, _cone_dropped(task, enc.task)
                raise exc
            if enc.frozen:  # not a proof: plans that start those processes were not searched
                out.status = "no-plan-inactive"
                names = sorted(s.removeprefix(ACT) for s in enc.frozen)
                out.reason = ", ".join(names)
            return out
        n = result.bound
        start = time.perf_counter()
        seen = len(out.rejected)
        tidy_s = STAGE_TIDY_S if search.stage else None
        decoded = _decode_some_model(
            task, enc, n, deadline, out.rejected, tidy_s, accept=search.accept
        )
        out.timings["decode+validate"] = time.perf_counter() - start
        # no printable plan at this bound: more happenings may give one
        todo = [*result.open_below, *(m for m in todo if m > n)]
        if decoded is None and len(out.rejected) > seen and _settles_lazily(enc):
            # the validator met what the cheaper formula leaves out: the exact one,
            # from the first bound again (the two formulas differ, not only add)
            exact = replace(config, settle_rounds=1)  # the same task: the same waiting points
            enc = _encoder(task, exact, search, also, enc.waits, enc.empty)
            todo, out.resettled, out.rejected = search.bounds, len(out.rejected), []
    plan, report = decoded
    out.status, out.bound, out.plan, out.report = "plan", n, plan, report
    if target is not None:
        start = time.perf_counter()
        until = deadline_for(search.optimize, deadline, time.time() - began)
        out.plan, out.report, out.optimal = improve(task, enc, n, (plan, report), target, until)
        out.objective = describe(target, out.report)
        out.timings["optimize"] = time.perf_counter() - start
    if config.trim_plan and (config.agenda_trim_s > 0 or not search.stage):
        start = time.perf_counter()
        # tidying is worth a share of the search's time, not ten seconds of a 1 s plan
        until = short_deadline(deadline, time.time() - began)
        if search.stage:  # a goal agenda's search: a short plan; the next search starts
            until = min(until, time.time() + config.agenda_trim_s)  # from its end, at rest
        out.plan, out.report = trim_plan(task, out.plan, out.report, until, at_rest=search.stage)
        out.timings["trim"] = time.perf_counter() - start
    return out


def _encoder(
    task: ir.Task,
    config: EncodingConfig,
    search: Search,
    also: frozenset[str],
    waits: list | None = None,
    empty: ValidationReport | None = None,
    seconds: float | None = None,
) -> HappeningEncoder:
    """The search's encoder, set up within ``seconds`` (else :class:`_SearchOverran`)."""
    backend = make_backend(search.backend, config.tactics, config.z3_options)
    if config.random_seed and backend.can_reseed:  # before any assertion: a fresh solver
        backend.reseed(config.random_seed)
    with timebox(seconds, _SearchOverran):  # (not the solver's making: z3's context)
        return HappeningEncoder(task, config, backend, also, waits, empty)


def _settles_lazily(enc: HappeningEncoder) -> bool:
    config = enc.config
    return config.settle_on_rejection and config.settle_rounds == 0 and enc.steering


def _cone_dropped(task: ir.Task, kept: ir.Task) -> bool:
    parts = ("actions", "processes", "events")
    return any(len(getattr(kept, p)) < len(getattr(task, p)) for p in parts)


def _decode_some_model(
    task: ir.Task,
    enc: HappeningEncoder,
    n: int,
    deadline: float | None,
    rejected: list[str],
    tidy_s: float | None = None,
    tries: int = 4,
    accept: Any = None,
) -> tuple[Plan, ValidationReport] | None:
    """The first model of bound ``n`` that gives a validated plan: a model whose actions
    work only at irrational instants, or whose plan the validator rejects (an encoding
    approximation, recorded in ``rejected``), is excluded and the solver asked again;
    so is one whose validated plan ``accept(plan, report)`` refuses. The plan's times
    are tidied for at most ``tidy_s`` seconds (boxed; None: until ``deadline``)."""
    for _ in range(tries):
        try:
            found = decode(task, enc, n, deadline=deadline, tidy_s=tidy_s)
            if accept is None or accept(*found):
                return found
            raise NoRationalSchedule("no search can start after the plan (irrational state)")
        except (NoRationalSchedule, RejectedModel) as exc:
            if isinstance(exc, RejectedModel):
                rejected.append(str(exc))
            # the first rejection: activities settled as the validator does, from the
            # exact truth, may keep these actions with other times; else exclude them
            strengthened = isinstance(exc, RejectedModel) and settle_from_exact(
                enc, enc.config.rounds_on_rejection
            )
            if not strengthened:
                block_pattern(enc, n)
            if enc.b.check([enc.end_literal(n)], remaining(deadline)) != "sat":
                return None
    return None


def _unknown_status(enc: HappeningEncoder, deadline: float | None) -> tuple[str, str]:
    reason = getattr(enc.b, "reason", "") or ""
    if "memory" in reason:
        return "out-of-memory", reason
    if (deadline is not None and time.time() >= deadline - 0.05) or "timeout" in reason:
        return "out-of-time", reason or "time limit"
    if "cancel" in reason:
        return "out-of-time", reason
    return "solver-unknown", reason
