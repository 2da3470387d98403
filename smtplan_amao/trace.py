"""The validator's report: the trace of happenings, the first failure, JSON.

See :mod:`smtplan_amao.validate` for the semantics that produce it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .evaluate import State
from .plan import Plan, format_time, plan_to_json
from .roots import Num, to_float


@dataclass
class Happening:
    time: Num
    actions: list[str] = field(default_factory=list)
    events: list[str] = field(default_factory=list)
    processes: tuple[str, ...] = ()  # active after the happening
    state: State = field(default_factory=State)
    order: list[str] = field(default_factory=list)  # "action (a)" / "event (e)" as applied

    def to_json(self) -> dict[str, Any]:
        return {
            "time": format_time(self.time),
            "time_float": to_float(self.time),
            "actions": self.actions,
            "events": self.events,
            "processes": list(self.processes),
            "order": self.order,
            "state": self.state.to_json(),
        }


@dataclass
class Failure:
    kind: str  # precondition, unknown-action, goal, livelock, effect, undefined, zeno
    time: Num
    happening: int
    message: str
    condition: str | None
    state: State

    def describe(self) -> str:
        text = (
            f"invalid at time {format_time(self.time)} (happening {self.happening}): {self.message}"
        )
        if self.condition:
            text += f"\n  failed condition: {self.condition}"
        return text + "\n  state:\n    " + self.state.describe().replace("\n", "\n    ")


@dataclass(frozen=True)
class Checkpoint:
    """The simulation right before the plan's steps at ``instant``: the state, the
    activity and the trace there (the last happening, at ``instant``, with the events
    that fired before the steps). A plan with the same steps before ``instant`` and
    some step at it is simulated on from here as from the start."""

    instant: Num
    state: State
    dynamics: Any
    trace: tuple[Happening, ...]


@dataclass
class ValidationReport:
    plan: Plan
    happenings: list[Happening]
    final_state: State
    failure: Failure | None
    end_time: Num
    checkpoints: list[Checkpoint] = field(default_factory=list)

    @property
    def valid(self) -> bool:
        return self.failure is None

    def describe(self) -> str:
        if self.failure is not None:
            return "Plan INVALID: " + self.failure.describe()
        return (
            f"Plan valid: {len(self.plan.steps)} steps, {len(self.happenings)} happenings, "
            f"goal holds at end time {format_time(self.end_time)}"
        )

    def fired(self) -> list[tuple[Num, list[str]]]:
        """(time, names) of the events the simulation fired, per happening with some."""
        return [(h.time, h.events) for h in self.happenings if h.events]

    def to_json(self) -> dict[str, Any]:
        data = plan_to_json(self.plan, "valid" if self.valid else "invalid", self.fired())
        data["trace"] = [h.to_json() for h in self.happenings]
        data["final_state"] = self.final_state.to_json()
        data["failure"] = None if self.failure is None else _failure_json(self.failure)
        return data


def _failure_json(f: Failure) -> dict[str, Any]:
    return {
        "kind": f.kind,
        "time": format_time(f.time),
        "time_float": to_float(f.time),
        "happening": f.happening,
        "message": f.message,
        "condition": f.condition,
        "state": f.state.to_json(),
    }
