"""The ``smtplan-amao`` command line: one click group, commands from a registry.

Every error becomes one message on stderr and a documented exit code (see README);
no traceback reaches the user unless ``SMTPLAN_DEBUG=1`` is set.
"""

from __future__ import annotations

import atexit
import importlib
import importlib.util
import json
import os
import sys

import click

from .errors import ExitCode, SmtplanError
from .pipeline import load_task, task_sizes

# name -> (module, attribute): commands that live in their own modules.
COMMANDS = {
    "validate": ("smtplan_amao.cli_validate", "validate"),
    "plan": ("smtplan_amao.cli_plan", "plan"),
    "generate": ("smtplan_amao.cli_generate", "generate"),
    "bench": ("smtplan_amao.cli_bench", "bench"),
    "report": ("smtplan_amao.cli_bench", "report"),
    "ablate": ("smtplan_amao.cli_bench", "ablate"),
    "show": ("smtplan_amao.cli_show", "show"),
    "trajectory": ("smtplan_amao.cli_show", "trajectory"),
}


class _Group(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(super().list_commands(ctx)) | set(_available()))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        command = super().get_command(ctx, name)
        if command is None and name in _available():
            module, attr = COMMANDS[name]
            command = getattr(importlib.import_module(module), attr)
        return command


def _available() -> list[str]:
    """Registered commands whose module is installed (optional parts may be absent)."""
    return [n for n, (m, _) in COMMANDS.items() if importlib.util.find_spec(m) is not None]


@click.group(cls=_Group)
@click.version_option(package_name="smtplan-amao")
def cli() -> None:
    """smtplan-amao: an SMT-based PDDL+ planner with an exact plan validator."""


@cli.command("parse")
@click.argument("domain", type=click.Path(dir_okay=False))
@click.argument("problem", type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print the sizes as JSON.")
def parse_command(domain: str, problem: str, as_json: bool) -> None:
    """Parse and ground DOMAIN and PROBLEM; print the sizes of the ground task."""
    warnings: list = []
    timings: dict[str, float] = {}
    task = load_task(domain, problem, warnings, timings)
    print_warnings(warnings)
    sizes = task_sizes(task)
    if as_json:
        click.echo(json.dumps({**sizes, "seconds": timings}, indent=2))
        return
    click.echo(f"domain {task.domain_name}, problem {task.problem_name}")
    for key, value in sizes.items():
        click.echo(f"{key.replace('_', ' ')}: {value}")
    click.echo("passes: " + ", ".join(f"{k} {v:.3f}s" for k, v in timings.items()))


def print_warnings(warnings: list) -> None:
    for w in warnings:
        click.echo(str(w), err=True)


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI and map every failure to its exit code."""
    try:
        # click returns the code given to ctx.exit() (a verdict such as "plan invalid")
        code = cli.main(args=argv, prog_name="smtplan-amao", standalone_mode=False)
    except SmtplanError as exc:
        click.echo(str(exc), err=True)
        return exc.exit_code
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        exc.show()
        return ExitCode.USAGE
    except click.exceptions.Abort:
        return ExitCode.USAGE
    except MemoryError:
        click.echo("error: out of memory", err=True)
        return ExitCode.OUT_OF_MEMORY
    except OSError as exc:  # an output path that cannot be written: the command line's
        if exc.filename is None:  # not about a path given to us: a bug
            return _internal(exc)
        click.echo(f"error: {exc.filename}: {exc.strerror}", err=True)
        return ExitCode.USAGE
    except Exception as exc:  # noqa: BLE001 - the last line of defence, by design
        return _internal(exc)
    return code if isinstance(code, int) else ExitCode.OK


def run() -> None:
    """The console script: ``main``, then out without the interpreter's teardown.

    Freeing every module, term and z3 context at exit is a tenth of a second that
    nobody waits for (about 7% of a 12-link plan of a second). The output is flushed
    and the exit handlers run first (a portfolio's members are stopped, the yices back
    end's solvers reaped): only the objects are left to the operating system."""
    code = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing more can be said there
            pass
    atexit._run_exitfuncs()
    os._exit(code)


def _internal(exc: Exception) -> int:
    if os.environ.get("SMTPLAN_DEBUG"):
        raise exc
    click.echo(f"internal error: {type(exc).__name__}: {exc}", err=True)
    return ExitCode.INTERNAL_ERROR


if __name__ == "__main__":
    run()
