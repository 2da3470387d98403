"""``smtplan-amao plan``: find a timed plan with the SMT encoding, validate it, print it.

Exit codes (see README): 0 plan found, 10 no plan within --bound-max happenings,
23 out of time, 22 out of memory, 30 input error, 34 unsupported feature, 35 internal
error (for instance a plan the validator rejects: such a plan is never printed).
"""

from __future__ import annotations

import json
import resource
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import click

from . import ir
from .backend_registry import BACKENDS
from .deepen import BoundRecord
from .encode_flows import polynomial_part
from .encoding_config import DEFAULT_PRESET, EncodingConfig, get_preset, portfolios, presets
from .errors import InputError, OutOfTime
from .lifetime import within_cpu_limit
from .pipeline import load_task, timed
from .plan import format_time, plan_to_json, write_val
from .plan_durative import fold
from .plan_optimize import AUTO_BUDGET_S, TARGETS
from .planner import Outcome, plan_task
from .portfolio import DEFAULT_ENCODING, members_for, plan_portfolio
from .read_common import Warning_
from .timebox import timebox


def _limit_memory(megabytes: int | None, members: int = 1) -> None:
    """Cap the address space (Python and z3) and tell z3 its own budget. The
    ``members`` of a portfolio (forked after this) share what is not yet in use: each
    may grow by an equal part of it, so that together they keep to the limit."""
    if megabytes is None:
        return
    import z3

    in_use = _address_space_mb()
    share = (megabytes - in_use) // members
    if share < 32:  # z3 cannot even start below this: report, do not crash
        each = f" ({members} processes)" if members > 1 else ""
        raise MemoryError(f"--memory-limit {megabytes} MB is below the {in_use} MB in use{each}")
    z3.set_param("memory_max_size", max(16, int(share * 0.8)))
    limit = (in_use + share) * 1024 * 1024
    _, hard = resource.getrlimit(resource.RLIMIT_AS)
    if hard != resource.RLIM_INFINITY:
        limit = min(limit, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))


def _address_space_mb() -> int:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmSize:"):
                return int(line.split()[1]) // 1024
    except OSError:
        pass
    return 0


@contextmanager
def _memory_guard() -> Iterator[None]:
    """z3's own out-of-memory error becomes the documented out-of-memory exit."""
    import z3

    try:
        yield
    except z3.Z3Exception as exc:
        if "memory" in str(exc).lower():
            raise MemoryError(str(exc)) from exc
        raise


@contextmanager
def _time_guard(limit: float | None, grace: float = 1.0) -> Iterator[None]:
    """``--time-limit`` as a hard limit: the solver's checks watch the deadline, but a
    pure-Python phase (decoding, validating exact algebraic numbers) may not, so an
    alarm ends the run with the out-of-time exit ``grace`` seconds after it."""
    if limit is None:
        yield
        return
    message = f"out of time (the {limit:g} s limit passed outside the solver)"
    with timebox(limit + grace, lambda: OutOfTime(message)):
        yield


def _progress(verbose: bool, member: str = "") -> Any:
    tag = f"[{member}] " if member else ""  # which member of a portfolio

    def show(r: BoundRecord) -> None:
        if verbose:
            size = f", {r.variables} variables, {r.assertions} assertions" if r.variables else ""
            where = f"search {r.search}, " if r.search else ""  # of the goal agenda
            click.echo(
                f"{tag}{where}bound {r.bound}: {r.result} (encode {r.encode_s:.3f}s, "
                f"solve {r.solve_s:.3f}s{size})",
                err=True,
            )

    return show


def outcome_json(out: Outcome) -> dict[str, Any]:
    data: dict[str, Any] = {"status": out.status, "bound": out.bound, "backend": out.backend}
    if out.plan is not None:
        data["makespan"] = format_time(out.plan.end())
        data["makespan_float"] = float(out.plan.end())
        events = out.report.fired() if out.report is not None else []  # as validated
        data["plan"] = plan_to_json(out.plan, events=events)
    if out.optimal is not None:
        data["optimal_at_bound"] = out.optimal
        data["objective"] = out.objective
    data["bounds"] = [
        {
            "bound": r.bound,
            "result": r.result,
            "encode_s": round(r.encode_s, 6),
            "solve_s": round(r.solve_s, 6),
            "variables": r.variables,
            "assertions": r.assertions,
            **({"search": r.search} if r.search else {}),
        }
        for r in out.records
    ]
    data["seconds"] = {k: round(v, 6) for k, v in out.timings.items()}
    if out.reason:
        data["reason"] = out.reason
    data["rejected_models"] = len(out.rejected)
    if out.cone_rejected:
        data["cone_rejected_models"] = out.cone_rejected
    if out.resettled:
        data["rejected_before_exact_settling"] = out.resettled
    return data


def _message(out: Outcome, bound_max: int) -> str:
    if out.status == "no-plan-in-bound":
        if out.reason:  # proved for every bound
            return f"no plan: {out.reason}"
        checked = [r.bound for r in out.records]
        if checked != list(range(bound_max + 1)) and checked:  # --step, a stride, a minimum
            shown = ", ".join(map(str, checked if len(checked) < 6 else checked[:3]))
            more = "" if len(checked) < 6 else f", ..., {checked[-1]}"
            return f"no plan at the bounds checked ({shown}{more})"
        return f"no plan with at most {bound_max} happenings"
    if out.status == "no-plan-inactive":
        return (
            f"unsupported PDDL+ feature: no plan with at most {bound_max} happenings keeps"
            f" inactive the processes whose flows are not polynomial in time ({out.reason}),"
            " and plans that start them are not searched"
        )
    if out.status == "out-of-time":
        return "out of time" + (f" ({out.reason})" if out.reason else "")
    if out.status == "out-of-memory":
        return "out of memory" + (f" ({out.reason})" if out.reason else "")
    return f"internal error: the solver gave up ({out.reason or 'unknown'})"


def _inactive_warnings(task: ir.Task, configs: list[EncodingConfig]) -> list[Warning_]:
    """Name every process whose flow the encoding cannot integrate and keeps inactive."""
    if all(c.for_task(task).non_polynomial == "refuse" for c in configs):
        return []
    return [
        Warning_(
            f"process {proc.name} is kept inactive in every plan searched (a plan that needs"
            f" it is not found): {reason.message}",
            reason.position,
        )
        for proc, reason in polynomial_part(task)[1]
    ]


def _list_encodings(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
    """Eager: the presets are listed before DOMAIN and PROBLEM are asked for."""
    if not value or ctx.resilient_parsing:
        return
    for name, preset in presets().items():
        click.echo(f"{name}: {preset.description}")
    for name, race in portfolios().items():
        click.echo(f"{name}: {race.description} [{', '.join(race.members)}]")
    ctx.exit(0)


COMPLETE_OPTIONS = ("bound_min", "bound_max", "step", "emit_smt2")  # ask for its bounds


def _encoding_spec(ctx: click.Context, opts: dict[str, Any]) -> str:
    """``--encoding``, else the race, or the complete search (``default``) when a bound,
    ``--emit-smt2`` or an explicit ``--optimize`` target asks for what only it gives
    (the least bound, every bound's formula, the optimum at the bound found)."""
    if opts["encoding"] is not None:
        return opts["encoding"]
    source = ctx.get_parameter_source
    given = any(source(o) != click.core.ParameterSource.DEFAULT for o in COMPLETE_OPTIONS)
    return (
        DEFAULT_PRESET if given or opts["optimize"] in ("makespan", "metric") else DEFAULT_ENCODING
    )


@click.command("plan")
@click.argument("domain", type=click.Path(dir_okay=False))
@click.argument("problem", type=click.Path(dir_okay=False))
@click.option(
    "--encoding",
    help="Preset in encodings/; A,B: a portfolio, one process per preset, first plan wins "
    f"[default: {DEFAULT_ENCODING}; {DEFAULT_PRESET}, the complete search, with a bound, "
    "--emit-smt2 or --optimize makespan/metric].",
)
@click.option(
    "--backend",
    type=click.Choice(sorted(BACKENDS)),
    help="The solver (default: the preset's, else z3).",
)
@click.option("--bound-min", type=click.IntRange(0), default=0, show_default=True)
@click.option("--bound-max", type=click.IntRange(0), default=30, show_default=True)
@click.option("--step", type=click.IntRange(1), default=1, show_default=True)
@click.option("--time-limit", type=click.FloatRange(0, min_open=True), help="Seconds.")
@click.option("--memory-limit", type=click.IntRange(16), help="Megabytes (enforced).")
@click.option("--plan-file", type=click.Path(dir_okay=False), help="Also write the plan here.")
@click.option("--format", "fmt", type=click.Choice(["val", "json"]), default="val")
@click.option("--emit-smt2", type=click.Path(file_okay=False), help="One SMT-LIB2 file per bound.")
@click.option(
    "--optimize",
    type=click.Choice(TARGETS),
    default="auto",
    show_default=True,
    help="At the bound found: the earliest end (makespan), the problem's :metric, or none; "
    f"auto: the metric if the problem has one, for half the search's time (1 to "
    f"{AUTO_BUDGET_S:g} s).",
)
@click.option(
    "--list-encodings",
    is_flag=True,
    is_eager=True,
    expose_value=False,
    callback=_list_encodings,
    help="List the presets and exit (DOMAIN and PROBLEM not needed).",
)
@click.option("-v", "--verbose", is_flag=True, help="Timing of every phase, formula sizes.")
@click.pass_context
def plan(ctx: click.Context, domain: str, problem: str, **opts: Any) -> None:
    """Plan DOMAIN/PROBLEM; print a plan that our validator accepts."""
    from .cli import print_warnings

    if opts["bound_min"] > opts["bound_max"]:
        raise InputError("--bound-min is larger than --bound-max")
    names, note = members_for(_encoding_spec(ctx, opts))
    configs = [get_preset(name) for name in names]
    many = len(configs) > 1  # a portfolio (plan_portfolio checks its size)
    warnings: list = []
    timings: dict[str, float] = {}
    began, limit = time.time(), opts["time_limit"]
    with _time_guard(limit):  # grounding a large product of parameters takes long too
        task = load_task(domain, problem, warnings, timings)
    left = None if limit is None else max(0.001, limit - (time.time() - began))
    print_warnings(warnings + _inactive_warnings(task, configs))
    if note:
        click.echo(note, err=True)
    verbose = opts["verbose"]
    # after parsing and imports: the search is capped
    _limit_memory(opts["memory_limit"], len(configs))

    def run(config: EncodingConfig) -> Outcome:
        emit = Path(opts["emit_smt2"]) if opts["emit_smt2"] else None
        if emit and many:  # one folder per member
            emit = emit / config.name
        return plan_task(
            task,
            config,
            opts["backend"],
            range(opts["bound_min"], opts["bound_max"] + 1, opts["step"]),
            within_cpu_limit(left),  # in the process that searches: a member's own limit
            emit,
            opts["optimize"],
            _progress(verbose, config.name if many else ""),
            measure=verbose or opts["fmt"] == "json",
        )

    with timed(timings, "plan"), _memory_guard(), _time_guard(left):
        name, out = plan_portfolio(configs, run) if many else (configs[0].name, run(configs[0]))
    out.timings = {**timings, **out.timings}
    _report(out, opts, name if many else None)
    ctx.exit(out.exit_code)


def _report(out: Outcome, opts: dict[str, Any], winner: str | None) -> None:
    if opts["verbose"] and winner:
        click.echo(f"portfolio: {winner} answered", err=True)
    if opts["verbose"]:
        if out.backend:  # (none when no member of a portfolio answered)
            click.echo(f"backend: {out.backend}", err=True)
        for name, seconds in out.timings.items():
            click.echo(f"time {name}: {seconds:.3f}s", err=True)
        if out.waiting_points:
            click.echo(f"waiting points: {out.waiting_points}", err=True)
        if out.plan is not None and out.reason:  # how the plan was found (the agenda)
            click.echo(out.reason, err=True)
        if out.rejected:  # models the validator rejected, excluded before this answer
            click.echo(f"rejected models: {len(out.rejected)}", err=True)
        if out.resettled:  # the search started again with the exact settling
            click.echo(
                f"rejected models before settling exactly: {out.resettled};"
                " searched again with settle_rounds = 1",
                err=True,
            )
        if out.cone_rejected:  # the search started again without the cone of influence
            click.echo(
                f"rejected models with the cone of influence: {out.cone_rejected};"
                " searched again with the whole task",
                err=True,
            )
    text = None if out.plan is None else write_val(fold(out.plan))  # (A args) [d]
    if opts["fmt"] == "json":
        data = outcome_json(out)
        if winner:
            data["encoding"] = winner
        click.echo(json.dumps(data, indent=2))
    elif text is not None:
        sys.stdout.write(text)
        if out.optimal is not None:
            state = "optimal" if out.optimal else "not proven optimal"
            # a bound of the search, not of all plans: a longer plan may do better
            among = f"among plans of at most {out.bound + 1} happenings"
            click.echo(f"; {out.objective} ({state} at bound {out.bound}, {among})")
    if out.plan is None:
        click.echo(_message(out, opts["bound_max"]), err=True)
    elif opts["plan_file"]:  # after printing: a path that cannot be written loses nothing
        Path(opts["plan_file"]).write_text(text)
