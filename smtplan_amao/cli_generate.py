"""``smtplan-amao generate``: write the AMAO benchmark grid (problems, witnesses, manifest)."""

from __future__ import annotations

from collections import Counter
from fractions import Fraction
from pathlib import Path

import click

from .amao_generate import DEFAULT_LINKS, DEFAULT_MCU, DEFAULT_MCUA, Grid, generate_suite
from .amao_problem import FORMULATIONS, decimal


def _ints(text: str) -> tuple[int, ...]:
    return tuple(int(x) for x in text.split(",") if x.strip())


def _fractions(text: str) -> tuple[Fraction, ...]:
    return tuple(Fraction(x.strip()) for x in text.split(",") if x.strip())


def _csv(values: tuple) -> str:
    return ",".join(decimal(Fraction(v)) for v in values)


@click.option(
    "--out",
    "out",
    type=click.Path(file_okay=False, path_type=Path),
    required=True,
    help="Directory to write problems/, witnesses/, manifest.csv, redraws.csv.",
)
@click.option(
    "--links", default=_csv(DEFAULT_LINKS), show_default=True, help="Comma-separated chain sizes."
)
@click.option("--tasks", default=5, show_default=True, help="Base tasks per size.")
@click.option("--nog/--no-nog", default=True, show_default=True, help="Include NoG.")
@click.option(
    "--mcu",
    default=_csv(DEFAULT_MCU),
    show_default=True,
    help="MCU gravity speeds (deg/s), comma-separated; empty for none.",
)
@click.option(
    "--mcua",
    default=_csv(DEFAULT_MCUA),
    show_default=True,
    help="MCUA accelerations (deg/s^2), comma-separated; empty for none.",
)
@click.option(
    "--formulations",
    default=",".join(FORMULATIONS),
    show_default=True,
    help="Formulations to write: original, modified.",
)
@click.option("--seed", default=2024, show_default=True, help="Random seed.")
@click.option(
    "--jobs",
    default=1,
    show_default=True,
    help="Worker processes (the output does not depend on it).",
)
def _generate(
    out: Path,
    links: str,
    tasks: int,
    nog: bool,
    mcu: str,
    mcua: str,
    formulations: str,
    seed: int,
    jobs: int,
) -> None:
    """Generate AMAO problems with witness plans validated on every formulation."""
    forms = tuple(f.strip() for f in formulations.split(",") if f.strip())
    for f in forms:
        if f not in FORMULATIONS:
            raise click.BadParameter(f"unknown formulation {f!r}", param_hint="--formulations")
    grid = Grid(_ints(links), tasks, nog, _fractions(mcu), _fractions(mcua), forms, seed)
    redraws = generate_suite(grid, out, progress=click.echo, jobs=jobs)
    count = len(grid.links) * tasks * len(grid.variants()) * len(forms)
    click.echo(f"wrote {count} problems to {out}")
    click.echo(f"{len(redraws)} base task(s) redrawn (see {out / 'redraws.csv'})")
    for reason, n in sorted(Counter(_kind(r.variant, r.reason) for r in redraws).items()):
        click.echo(f"  {n:4d}  {reason}")


def _kind(variant: str, reason: str) -> str:
    head = reason.split(" at time ")[0].split(" (")[0]
    return head if variant == "-" else f"{variant}: {head[:80]}"


generate = click.command("generate")(_generate)
