"""``smtplan-amao validate``: exact simulation of a plan, our own semantics."""

from __future__ import annotations

import json

import click

from .errors import ExitCode, UnsupportedFeature
from .pipeline import load_task, timed
from .plan import read_plan
from .validate import validate as validate_plan


@click.command("validate")
@click.argument("domain", type=click.Path(dir_okay=False))
@click.argument("problem", type=click.Path(dir_okay=False))
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print the report (with the trace) as JSON.")
@click.option(
    "--with-val",
    is_flag=True,
    help="Also ask VAL (the optional 'val' extra) for a second opinion; our verdict decides.",
)
@click.option("-v", "--verbose", is_flag=True, help="Print the time of every pass.")
@click.pass_context
def validate(
    ctx: click.Context,
    domain: str,
    problem: str,
    plan_file: str,
    as_json: bool,
    with_val: bool,
    verbose: bool,
) -> None:
    """Validate PLAN (our format, ENHSP's or JSON) for DOMAIN and PROBLEM.

    Exit 0 when the plan is valid, 1 with the first violation when it is not.
    """
    from .cli import print_warnings

    warnings: list = []
    timings: dict[str, float] = {}
    task = load_task(domain, problem, warnings, timings)
    print_warnings(warnings)
    with timed(timings, "read plan"):
        plan = read_plan(plan_file)
    with timed(timings, "validate"):
        report = validate_plan(task, plan)
    second = _second_opinion(domain, problem, plan, timings) if with_val else None
    if as_json:
        data = report.to_json()
        if second is not None:
            data["val"] = {"verdict": second.verdict, "reason": second.reason}
        click.echo(json.dumps(data, indent=2))
    else:
        click.echo(report.describe())
        if second is not None:
            click.echo(second.describe())
    if second is not None and second.verdict != "cannot-judge" and second.valid != report.valid:
        click.echo("warning: our validator and VAL disagree (see README, 'VAL')", err=True)
    if verbose:
        click.echo("passes: " + ", ".join(f"{k} {v:.3f}s" for k, v in timings.items()), err=True)
    if report.failure is not None and report.failure.kind == "unsupported":
        ctx.exit(ExitCode.UNSUPPORTED)  # not a verdict on the plan: it could not be simulated
    ctx.exit(ExitCode.OK if report.valid else ExitCode.PLAN_INVALID)


def _second_opinion(domain: str, problem: str, plan, timings: dict):
    from .val import ValUnavailable, validate_with_val

    with timed(timings, "VAL"):
        try:
            return validate_with_val(domain, problem, plan)
        except ValUnavailable as exc:
            raise UnsupportedFeature(f"--with-val needs VAL: {exc}") from None
