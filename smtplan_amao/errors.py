"""Errors with positions and breadcrumbs, and the documented exit codes."""

from __future__ import annotations

from dataclasses import dataclass, field


class ExitCode:
    """Process exit codes, modelled on Fast Downward's driver (see README)."""

    OK = 0  # plan found / plan valid
    PLAN_INVALID = 1  # `validate`: the plan violates the semantics or misses the goal
    USAGE = 2  # bad command line (click's own code)
    NO_PLAN_IN_BOUND = 10  # `plan`: no plan with at most --bound-max happenings (or none at all)
    OUT_OF_MEMORY = 22
    OUT_OF_TIME = 23
    INPUT_ERROR = 30  # syntax, type or reference error in a domain, problem or plan
    UNSUPPORTED = 34  # a PDDL+ feature outside the supported fragment
    INTERNAL_ERROR = 35  # a bug: e.g. the planner produced a plan the validator rejects


@dataclass(frozen=True)
class Position:
    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


class SmtplanError(Exception):
    """Base class: carries the exit code the CLI turns it into."""

    exit_code = ExitCode.INTERNAL_ERROR


@dataclass
class InputError(SmtplanError):
    """A problem in user input, reported as one line plus details.

    The message reads ``file:line:col: error: <what> (in domain > action a >
    effect): expected <expected>, found <found>``.
    """

    message: str
    position: Position | None = None
    breadcrumb: tuple[str, ...] = ()
    expected: str | None = None
    found: str | None = None
    hint: str | None = field(default=None)
    exit_code = ExitCode.INPUT_ERROR

    def __str__(self) -> str:
        where = f"{self.position}: " if self.position else ""
        text = f"{where}error: {self.message}"
        if self.breadcrumb:
            text += f" (in {' > '.join(self.breadcrumb)})"
        details = []
        if self.expected is not None:
            details.append(f"expected {self.expected}")
        if self.found is not None:
            details.append(f"found {self.found}")
        if details:
            text += ": " + ", ".join(details)
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text


class UnsupportedFeature(InputError):
    """Valid PDDL+ that this planner does not handle; the feature is named."""

    exit_code = ExitCode.UNSUPPORTED


class InternalError(SmtplanError):
    exit_code = ExitCode.INTERNAL_ERROR


class OutOfTime(SmtplanError):
    """The time limit passed in a phase that does not watch it itself (e.g. validating a
    plan with irrational instants); reported as the out-of-time exit."""

    exit_code = ExitCode.OUT_OF_TIME
