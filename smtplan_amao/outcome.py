"""A search's outcome: its status (one-to-one with the documented exit codes), the plan
and its validation, and what the search measured on the way."""

from __future__ import annotations

from dataclasses import dataclass, field

from .deepen import BoundRecord
from .errors import ExitCode
from .plan import Plan
from .validate import ValidationReport

STATUS_CODES = {
    "plan": ExitCode.OK,
    "no-plan-in-bound": ExitCode.NO_PLAN_IN_BOUND,
    "no-plan-inactive": ExitCode.UNSUPPORTED,  # none that keeps the frozen processes off
    "out-of-time": ExitCode.OUT_OF_TIME,
    "out-of-memory": ExitCode.OUT_OF_MEMORY,
    "solver-unknown": ExitCode.INTERNAL_ERROR,
}


@dataclass
class Outcome:
    status: str  # a key of STATUS_CODES
    bound: int | None = None
    plan: Plan | None = None
    report: ValidationReport | None = None
    records: list[BoundRecord] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    optimal: bool | None = None  # with --optimize: proven optimal at the bound
    reason: str = ""
    objective: str = ""  # with an optimisation: e.g. "makespan 10/3", "minimize (cost) = 5"
    rejected: list[str] = field(default_factory=list)  # models the validator rejected
    cone_rejected: int = 0  # ... in a first search with the cone of influence, given up
    resettled: int = 0  # models rejected before the search restarted with settle_rounds = 1
    waiting_points: int = 0  # happenings of the empty plan offered as starts (``wait_points``)
    backend: str = ""  # the solver that searched (a preset may choose it: ``backend``)

    @property
    def exit_code(self) -> int:
        return STATUS_CODES[self.status]
