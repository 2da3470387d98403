"""Exact, SMT-free simulation and validation of timed PDDL+ plans.

Semantics, case by case:

* **State.** True Boolean atoms plus exact numeric values (Fraction; a sympy exact
  number only after an event at an irrational instant). Time is exact too.
* **Actions.** The actions of one time point are applied in plan order. Each
  precondition is checked exactly against the state left by the previous action,
  including the events cascaded after it. An action the ground task does not have
  (unknown, or pruned by the grounder because its static part is false) is a
  violation.
* **Events** fire as soon as their precondition holds, at the time 0 initial
  state too and at the instant of the action whose effect enables them. A cascade
  is a sequence of levels: all enabled events fire together (effects evaluated in
  the state before the level), then the next level is computed, up to a fixpoint.
  An event that is still enabled right after it fired, or a cascade deeper than
  ``max_cascade``, is reported as a livelock; more than ``max_happenings``
  happenings (e.g. a Zeno bouncing ball) is reported as ``zeno``.
* **Strict thresholds / limits.** A process or event precondition is evaluated at an
  instant ``t`` with the flow that is active from ``t`` on: a comparison whose
  polynomial is exactly zero at ``t`` takes the sign of its first non-zero time
  derivative (the sign on ``(t, t + eps)``). An *event* is enabled when its
  precondition holds exactly at ``t`` or on ``(t, t + eps)``, i.e. it fires at the
  infimum of the instants at which it holds: ``(> (angle) 360)`` fires at the
  instant the angle reaches 360 while increasing. A *process* is active on the
  interval after ``t`` when its precondition holds on ``(t, t + eps)``; since the
  flow depends on the active processes, activity is iterated to a fixpoint.
  Action preconditions and the goal are checked exactly at their instant.
* **Processes** active at the same time add their rate terms per fluent. Their
  discrete (Boolean) effects, as in the paper's Original formulation, hold where the
  process runs: on the interval after each instant at which it is active. An event
  at that instant reads them in its right limit only (its precondition holds exactly
  at ``t`` on the instant's state, or on ``(t, t + eps)`` with them), and the state
  after the instant's cascade carries them into the interval. So an event that
  clears a flag a running process sets fires once where its precondition holds only
  at the instant (a link at 360 that gravity turns away at once), and is a livelock
  where it holds after the instant too.
* **Flow.** Between happenings the system is integrated in closed form
  (:mod:`smtplan_amao.flows`). A happening is created at the earliest instant in
  the interval at which an event becomes enabled or a process's activity changes:
  the candidates are the exact real roots (:mod:`smtplan_amao.roots`) of every
  comparison along the trajectory, inspected in order. Flow-triggered events at
  the time of a plan step fire before the step's actions, except the events compiled
  from invariants (over-all conditions, ``:constraint``): they are judged once, after
  the last action of the instant, with the motion that follows it, so an action that
  stops a flow exactly at an invariant's boundary keeps it (a refuel that starts when
  the fuel reaches 0; a durative action that ends as its condition would break).
* **Effects** of one action, or of all events of one cascade level, are applied
  simultaneously (see :mod:`smtplan_amao.evaluate`); conflicting writes are a
  violation (``effect``); reading a fluent without a value is ``undefined``.
* **Exact numbers.** Times and values are Fraction; after an event at an
  irrational instant (a quadratic crossing such as ``sqrt(5)``) they are exact
  sympy algebraic numbers, and later roots are found over that number field. A
  fluent that reaches a comparison's threshold at a crossing (``a * f + b`` vanishing
  there) takes the threshold's rational value ``-b / a``, the same number written
  simply. A sign is decided first by a rigorous interval enclosure
  (:mod:`smtplan_amao.interval_sign`), exactly (minimal polynomial) only when the
  enclosure contains zero. Each event at an irrational instant nests the numbers one
  level deeper, so a long MCUA trace can take minutes to check.
* **Goal** is checked at the plan's end time (the explicit end, else the last
  step's time), after the actions and cascades there.
* **Report.** Valid, or the first violation with its time, happening index,
  failed condition and state; the trace lists every happening (time, actions,
  events, active processes, state after).
"""

from __future__ import annotations

import dataclasses
import time
from fractions import Fraction
from typing import NoReturn

from . import ir, simstep
from .errors import UnsupportedFeature
from .evaluate import (
    EffectConflict,
    State,
    UndefinedFluent,
    apply_effects,
    failing_part,
    holds,
    initial_state,
    show_condition,
)
from .flows import advance, trajectories
from .gates import open_rests
from .plan import Plan, PlanStep
from .plan_durative import durative_names, unfold
from .roots import Num, compare, normalize
from .simstep import Dynamics, enabled_events, settle_with_signs
from .trace import Checkpoint, Failure, Happening, ValidationReport

__all__ = [
    "Failure",
    "Happening",
    "ValidationReport",
    "sample",
    "simulate",
    "state_at",
    "validate",
]

MAX_CASCADE = 100
MAX_HAPPENINGS = 2_000


class _Stop(Exception):
    def __init__(self, failure: Failure) -> None:
        self.failure = failure


class _Run:
    """One simulation: current time, state, active processes, trace."""

    def __init__(
        self, task: ir.Task, max_cascade: int, max_happenings: int, deadline: float | None = None
    ) -> None:
        self.task, self.max_cascade, self.max_happenings = task, max_cascade, max_happenings
        self.deadline = deadline  # time.monotonic() after which the run stops (a budget)
        self.time: Num = Fraction(0)
        self.state = initial_state(task)
        self.dyn: Dynamics = Dynamics((), {})
        self.trace: list[Happening] = []
        self.checkpoints: list[Checkpoint] = []

    def mark(self, instant: Num) -> None:
        """A checkpoint right before the steps at ``instant`` (its happening is open)."""
        trace = (*self.trace[:-1], _snapshot(self.trace[-1]))
        self.checkpoints.append(Checkpoint(instant, self.state, self.dyn, trace))

    def restore(self, point: Checkpoint) -> Happening:
        """Continue from ``point``: its open happening, copied (the run adds to it)."""
        self.time, self.state, self.dyn = point.instant, point.state, point.dynamics
        self.trace = [*point.trace[:-1], _snapshot(point.trace[-1])]
        self.checkpoints.append(point)  # this run's own too (the plan is the same there)
        return self.trace[-1]

    def fail(self, kind: str, message: str, condition: str | None = None) -> _Stop:
        if self.trace:
            self.close(self.trace[-1])
        index = len(self.trace) - 1
        return _Stop(Failure(kind, self.time, index, message, condition, self.state))

    def open_happening(self) -> Happening:
        happening = Happening(self.time)
        self.trace.append(happening)
        return happening

    def close(self, happening: Happening) -> None:
        happening.state, happening.processes = self.state, self.dyn.active

    def cascade(self, happening: Happening, final: bool = True) -> None:
        """Events to a fixpoint; invariants only in the ``final`` cascade of an instant
        (after its last action: the motion that follows the instant decides them)."""
        previous: set[str] = set()
        for _ in range(self.max_cascade):
            right, signs = self._running()
            if right is self.state:
                gated = open_rests(self.task.events, self.state.true)
                events = [(e, rest) for e, rest in gated if final or not e.invariant]
                fired = enabled_events(
                    [e for e, _ in events], self.state, self.dyn, signs, [r for _, r in events]
                )
            else:  # the running processes' flags count just after now only
                events = [e for e in self.task.events if final or not e.invariant]
                fired = simstep.enabled_across(events, self.state, right, signs)
            if not fired:
                self.state = right  # the interval after the instant starts with them
                return
            again = [e.name for e in fired if e.name in previous]
            if again:
                raise self.fail("livelock", f"event {again[0]} is still enabled after firing")
            self.state = self._apply([x for e in fired for x in e.effects])
            happening.events.extend(e.name for e in fired)
            happening.order.extend(f"event {e.name}" for e in fired)
            previous = {e.name for e in fired}
        raise self.fail("livelock", f"event cascade deeper than {self.max_cascade} levels")

    def _running(self) -> tuple[State, simstep.Signs]:
        """The state just after now: the instant's state with the Boolean effects of the
        processes that run from now on (settled again where those effects steer them),
        and the signs there; ``self.dyn`` the settled motion."""
        state = self.state
        for _ in range(self.max_cascade):
            self.dyn, signs = settle_with_signs(self.task, state) or self._chatter()
            # (few processes have discrete effects, and ``active`` is a tuple)
            procs = [p for p in self.task.processes if p.effects and p.name in self.dyn.active]
            if not procs:
                return state, signs
            after = self._apply([e for p in procs for e in p.effects], state)
            if after == state:
                return state, signs
            state = after
        raise self.fail("livelock", f"process effects deeper than {self.max_cascade} levels")

    def _chatter(self) -> NoReturn:
        raise self.fail("zeno", "process activity does not settle (chattering)")

    def _apply(self, effects: list[ir.Effect], state: State | None = None) -> State:
        try:
            return apply_effects(effects, self.state if state is None else state)
        except EffectConflict as exc:
            raise self.fail("effect", exc.message) from exc

    def act(self, step: PlanStep, happening: Happening, final: bool = True) -> None:
        action = self.task.action(step.action)
        if action is None:
            raise self.fail(
                "unknown-action",
                f"{step.action} (plan line {step.line}) is not a ground action of the task "
                "(unknown, or its static precondition is false)",
            )
        if not holds(action.precondition, self.state):
            part = failing_part(action.precondition, self.state)
            raise self.fail(
                "precondition", f"precondition of {step.action} fails", show_condition(part)
            )
        self.state = self._apply(list(action.effects))
        happening.actions.append(step.action)
        happening.order.append(f"action {step.action}")
        self.cascade(happening, final)

    def move_to(self, target: Num) -> None:
        """Let time flow to ``target``, creating happenings at every change."""
        while compare(self.time, target) < 0:
            if len(self.trace) > self.max_happenings:
                raise self.fail("zeno", f"more than {self.max_happenings} happenings (Zeno?)")
            if self.deadline is not None and time.monotonic() > self.deadline:
                raise self.fail("budget", "the simulation's time budget ran out")
            horizon = normalize(target - self.time)
            change = simstep.next_change(self.task, self.state, self.dyn, horizon)
            if change is None:  # nothing switches before the target: flow there
                traj = trajectories(self.dyn.rates, self.state.values)
                change = horizon, self.state.with_values(advance(traj, self.state.values, horizon))
            tau, self.state = change
            if compare(tau, horizon) == 0:
                tau = horizon  # the target itself (``self.time`` is then set to it exactly)
            self.time = target if tau is horizon else _add(self.time, tau)
            if compare(self.time, target) < 0:
                happening = self.open_happening()
                self.cascade(happening)
                self.close(happening)


def _snapshot(happening: Happening) -> Happening:
    lists = {k: list(getattr(happening, k)) for k in ("actions", "events", "order")}
    return dataclasses.replace(happening, **lists)


def _add(a: Num, b: Num) -> Num:
    return normalize(a + b)


def simulate(
    task: ir.Task,
    plan: Plan,
    until: Num | None = None,
    check_goal: bool = False,
    max_cascade: int = MAX_CASCADE,
    max_happenings: int = MAX_HAPPENINGS,
    deadline: float | None = None,
    resume: Checkpoint | None = None,
) -> ValidationReport:
    """Run ``plan`` on ``task``; with ``until``, stop at that time (a plan prefix); with
    ``deadline`` (``time.monotonic()``), fail as ``budget`` at the first happening after
    it; with ``resume`` (a checkpoint of another plan whose steps before its instant are
    this plan's, and which has steps at that instant too), start there."""
    plan = unfold(plan, durative_names(task))  # (A args) [d] as A@start, A@end
    run = _Run(task, max_cascade, max_happenings, deadline)
    end = plan.end() if until is None else until
    try:
        _execute(run, plan, end, resume)
        if check_goal and not holds(task.goal, run.state):
            raise run.fail(
                "goal", "goal does not hold", show_condition(failing_part(task.goal, run.state))
            )
        failure = None
    except UndefinedFluent as exc:
        failure = run.fail("undefined", exc.message).failure
    except ZeroDivisionError:  # PDDL: a quotient by zero has no value
        failure = run.fail("undefined", "an expression divides by zero").failure
    except UnsupportedFeature as exc:  # a process whose flow has no exact closed form
        failure = run.fail("unsupported", f"cannot simulate exactly: {exc.message}").failure
    except _Stop as stop:
        failure = stop.failure
    return ValidationReport(plan, run.trace, run.state, failure, end, run.checkpoints)


def _execute(run: _Run, plan: Plan, end: Num, resume: Checkpoint | None = None) -> None:
    groups = [(t, s) for t, s in plan.happenings() if compare(t, end) <= 0]
    if resume is None:
        happening = run.open_happening()
        run.cascade(happening, not groups or compare(groups[0][0], 0) > 0)
    else:
        groups = [(t, s) for t, s in groups if compare(t, resume.instant) >= 0]
        if not groups or compare(groups[0][0], resume.instant) != 0:
            raise ValueError("a plan resumed at a checkpoint has steps at its instant")
        happening = run.restore(resume)
    for instant, steps in groups:
        if compare(instant, run.time) > 0:
            run.close(happening)
            run.move_to(instant)
            happening = run.open_happening()
            run.cascade(happening, final=False)
            run.mark(instant)
        for k, step in enumerate(steps):
            run.act(step, happening, final=k == len(steps) - 1)
    run.close(happening)
    if compare(end, run.time) > 0:
        run.move_to(end)
        happening = run.open_happening()
        run.cascade(happening)
        run.close(happening)


def validate(
    task: ir.Task,
    plan: Plan,
    max_cascade: int = MAX_CASCADE,
    max_happenings: int = MAX_HAPPENINGS,
    resume: Checkpoint | None = None,
) -> ValidationReport:
    """Simulate the whole plan (from ``resume``, see :func:`simulate`) and check the
    goal at its end time."""
    return simulate(task, plan, None, True, max_cascade, max_happenings, resume=resume)


def state_at(task: ir.Task, report: ValidationReport, time: Num) -> State:
    """The exact state at ``time`` on the simulated trajectory (after any happening there)."""
    return simstep.state_at(task, report.happenings, time)


def sample(task: ir.Task, report: ValidationReport, times: list[Num]) -> list[State]:
    """Exact states at the given times (for trajectories and plots)."""
    return [simstep.state_at(task, report.happenings, t) for t in times]
