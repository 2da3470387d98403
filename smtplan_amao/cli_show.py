"""``smtplan-amao show`` (3D pictures, the ``viz`` extra) and ``trajectory`` (angles).

Both simulate PLAN with the exact validator. For a plan it rejects, the output goes
up to the failure (marked), the failure is printed on stderr and the exit code is 1,
as for ``validate``; a missing matplotlib is exit code 34.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import click

from . import ir
from .errors import ExitCode, InputError
from .exact_number import NumberOutOfRange, exact_number
from .kinematics import Chain, discover_chain
from .pipeline import load_task
from .plan import format_time, read_plan
from .validate import ValidationReport, validate

_PLANE_OPTIONS = [
    click.option("--horizontal-plane", help="Name of the horizontal plane (default: from names)."),
    click.option("--vertical-plane", help="Name of the vertical plane (default: from names)."),
]


def _planes(command):
    for option in reversed(_PLANE_OPTIONS):
        command = option(command)
    return command


def _exact(text: str | None, what: str) -> Fraction | None:
    if text is None:
        return None
    try:
        value = exact_number(text)
    except NumberOutOfRange:
        value = None
    if value is None:
        raise click.BadParameter(f"{what} must be a number such as 0.5 or 1/3")
    if value <= 0:
        raise click.BadParameter(f"{what} must be positive")
    return value


def _load(
    domain: str, problem: str, plan_file: str | None, hor: str | None, ver: str | None
) -> tuple[ir.Task, Chain, ValidationReport | None]:
    from .cli import print_warnings

    warnings: list = []
    task = load_task(domain, problem, warnings)
    print_warnings(warnings)
    chain = discover_chain(task, hor, ver)
    report = None if plan_file is None else validate(task, read_plan(plan_file))
    return task, chain, report


def _verdict(ctx: click.Context, report: ValidationReport | None) -> None:
    if report is not None and report.failure is not None:
        f = report.failure
        click.echo(
            f"plan INVALID, drawn up to the failure at t = {format_time(f.time)}: {f.message}",
            err=True,
        )
        ctx.exit(ExitCode.PLAN_INVALID)
    ctx.exit(ExitCode.OK)


@click.command("show")
@click.argument("domain", type=click.Path(dir_okay=False))
@click.argument("problem", type=click.Path(dir_okay=False))
@click.argument("plan_file", metavar="[PLAN]", required=False, type=click.Path(dir_okay=False))
@click.option("--out", "-o", required=True, type=click.Path(dir_okay=False), help=".png or .gif")
@click.option(
    "--link-length", default=1.0, show_default=True, type=click.FloatRange(min=0.0, min_open=True)
)
@click.option("--step", help="GIF sampling step in seconds (default: about 60 frames).")
@click.option("--max-frames", type=click.IntRange(min=2), help="Cap on frames (evenly thinned).")
@_planes
@click.pass_context
def show(
    ctx: click.Context,
    domain: str,
    problem: str,
    plan_file: str | None,
    out: str,
    link_length: float,
    step: str | None,
    max_frames: int | None,
    horizontal_plane: str | None,
    vertical_plane: str | None,
) -> None:
    """Draw the articulated object of PROBLEM in 3D: a PNG grid of the initial
    configuration and of every happening of PLAN, or a GIF of PLAN sampled in time."""
    from . import draw

    path = Path(out)
    suffix = path.suffix.lower()
    if suffix not in (".png", ".gif"):
        raise click.BadParameter("--out must end in .png or .gif")
    draw.pyplot()  # fail early (exit 34) without the viz extra
    task, chain, report = _load(domain, problem, plan_file, horizontal_plane, vertical_plane)
    if suffix == ".gif":
        if report is None:
            raise InputError("an animated GIF needs a PLAN; draw the configuration as .png")
        limit = max_frames or draw.MAX_GIF_FRAMES
        frames, marks = draw.gif_frames(
            task, chain, report, _exact(step, "--step"), link_length, limit
        )
        draw.write_gif(frames, marks, chain, path, link_length)
    else:
        limit = max_frames or draw.MAX_STILL_FRAMES
        frames, marks = draw.still_frames(task, chain, report, link_length, limit)
        draw.write_still(frames, marks, chain, path, link_length)
    click.echo(f"wrote {path} ({len(frames)} frames)")
    _verdict(ctx, report)


@click.command("trajectory")
@click.argument("domain", type=click.Path(dir_okay=False))
@click.argument("problem", type=click.Path(dir_okay=False))
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "--step", help="Sampling step in seconds, exact (0.5, 1/3); default: happenings only."
)
@click.option(
    "--format", "fmt", type=click.Choice(["json", "csv"]), default="json", show_default=True
)
@click.option("--out", "-o", type=click.Path(dir_okay=False), help="Output file (default: stdout).")
@_planes
@click.pass_context
def trajectory(
    ctx: click.Context,
    domain: str,
    problem: str,
    plan_file: str,
    step: str | None,
    fmt: str,
    out: str | None,
    horizontal_plane: str | None,
    vertical_plane: str | None,
) -> None:
    """Angles of every link on both planes at every happening of PLAN and every STEP,
    from the exact simulation (exact strings and floats)."""
    from . import trajectory as tr

    task, chain, report = _load(domain, problem, plan_file, horizontal_plane, vertical_plane)
    assert report is not None
    every = _exact(step, "--step")
    if every is not None and every > 0:
        count = tr.sample_count(tr.end_of(report), every)
        if count > tr.MAX_SAMPLES:
            raise click.BadParameter(
                f"{step} gives {count} samples up to the end; at most {tr.MAX_SAMPLES}",
                param_hint="--step",
            )
    traj = tr.build(task, report, chain, every)
    traj.meta = {"domain": domain, "problem": problem, "plan": plan_file}
    text = tr.render(traj, fmt)
    if out is None:
        click.echo(text, nl=not text.endswith("\n"))
    else:
        Path(out).write_text(text if text.endswith("\n") else text + "\n", encoding="utf-8")
    _verdict(ctx, report)
