"""Witness plans for AMAO problems, built by construction and checked by simulation.

The construction never calls the SMT planner. It sets the goal angles one link at a
time, from the link nearest the anchor (highest index) down, vertical plane first:
rotating link ``k`` (holding ``k+1``) moves links ``1..k`` only, so a link set earlier
is never disturbed by a later manipulation. Under gravity the next vertical
manipulation waits until the object is quiescent (no process active, every free link
at 0, 180 or 360, read from the exact simulation), and a vertical goal ``> lo`` (or
``< hi``) is met by turning the link to within one degree of the rest position on the
goal's side: gravity then only carries it to rest, which still satisfies the goal.
Horizontal goals are met by turning the link to its target angle (no gravity there).
The finished plan is validated on both formulations with the exact validator.
"""

from __future__ import annotations

import math
from dataclasses import replace
from fractions import Fraction

from . import ir
from .amao_problem import MANIPULATION_SPEED, BaseTask, Goal, Variant
from .plan import Plan, PlanStep
from .roots import Num, compare, normalize, to_float
from .validate import MAX_HAPPENINGS, simulate, validate

GAP = Fraction(1, 10)  # seconds between a stop and the next start (no simultaneous steps)
# MCUA with 12 or more links: an instant at which gravity stops is a root whose algebraic
# degree doubles when it depends on an earlier irrational instant, and the exact
# simulation soon becomes infeasible; such waits are refused (deterministically) as soon
# as an instant's exact text is longer than this.
GUARDED_LINKS = 12
MAX_TIME_TEXT = 60


class NoWitness(Exception):
    """The construction failed for this task and variant; the message says why."""


def _horizon(task: BaseTask, variant: Variant) -> Fraction:
    """A generous bound on the time gravity needs to bring the object to rest."""
    if variant.level == "mcu":
        per_link = Fraction(360) / variant.param
    elif variant.level == "mcua":
        per_link = Fraction(math.ceil(math.sqrt(1440 / float(variant.param))))
    else:
        return Fraction(0)
    return (task.links + 1) * 2 * per_link


def _settle(
    task: ir.Task, steps: list[PlanStep], t0: Fraction, horizon: Fraction, guarded: bool
) -> tuple[Num, ir.Task]:
    """Simulate ``steps`` (absolute times) from ``task``'s initial state, taken at ``t0``,
    until no process is active; return that instant and the task restarted there.

    ``guarded``: simulate one more happening at a time and refuse the task as soon as an
    instant needs nested radicals (see MAX_TIME_TEXT), before exact arithmetic explodes."""
    shifted = [PlanStep(s.time - t0, s.action) for s in steps]
    last = shifted[-1].time if shifted else Fraction(0)
    plan = Plan(shifted, end_time=last + horizon)
    cap = len(shifted) + 2 if guarded else MAX_HAPPENINGS
    while True:
        report = simulate(task, plan, max_happenings=cap)
        if guarded and max(len(str(h.time)) for h in report.happenings) > MAX_TIME_TEXT:
            raise NoWitness("exact simulation of the wait needs nested radicals")
        for happening in report.happenings:
            if compare(happening.time, last) >= 0 and not happening.processes:
                state = happening.state
                restarted = replace(task, init_true=state.true, init_values=dict(state.values))
                return _add(happening.time, t0), restarted
        if report.valid or len(report.happenings) < cap or cap >= MAX_HAPPENINGS:
            break
        cap += 1
    if not report.valid:
        raise NoWitness(f"simulation failed while waiting: {report.failure.describe()}")
    raise NoWitness(f"gravity still acting {to_float(horizon):g} s after t={to_float(t0):g}")


def _add(a: Num, b: Fraction) -> Num:
    return a + b if isinstance(a, Fraction) else normalize(a + b)


def _after(q: Num, t: Fraction) -> Fraction:
    """The first multiple of 1/10 strictly after q (or t itself when q == t)."""
    if compare(q, t) == 0:
        return t
    candidate = Fraction(math.floor(to_float(q) * 10), 10)
    while compare(candidate, q) <= 0:
        candidate += Fraction(1, 10)
    return candidate


def _set_point(goals: list[Goal], target: Fraction, plane: str) -> Fraction:
    """Where to turn the link: the target (horizontal) or near rest on the goal's side."""
    if plane == "h":
        return target
    (goal,) = goals
    if goal.op == ">":
        return 360 - min(Fraction(1), (360 - goal.value) / 2)
    return min(Fraction(1), goal.value / 2)


def _rotation(current: Fraction, goal_at: Fraction) -> tuple[str, Fraction]:
    """The shorter way round from ``current`` to ``goal_at``: direction and degrees."""
    diff = (goal_at - current) % 360
    if diff <= 180:
        return "increase", diff
    return "decrease", 360 - diff


def _manipulate(
    steps: list[PlanStep], k: int, plane: str, way: str, degrees: Fraction, t: Fraction
) -> Fraction:
    args = f"l{k + 1} l{k} {plane}"
    stop = t + degrees / MANIPULATION_SPEED
    steps.append(PlanStep(t, f"(start-{way} {args})"))
    steps.append(PlanStep(stop, f"(stop-{way} {args})"))
    return stop


def _order(task: BaseTask) -> list[tuple[int, str, list[Goal]]]:
    """Goal groups per (link, plane): vertical plane first, then from the anchor down."""
    groups: dict[tuple[int, str], list[Goal]] = {}
    for goal in task.goals:
        groups.setdefault((goal.link, goal.plane), []).append(goal)
    keys = sorted(groups, key=lambda kp: (kp[1] != "v", -kp[0]))
    return [(k, p, groups[k, p]) for k, p in keys]


class _Kinematics:
    """Exact angles under the robot alone (no gravity): what NoG and the horizontal
    plane need. A wrap at the end of a turn leaves the angle in [0, 360) when
    increasing and in (0, 360] when decreasing, as the events do."""

    def __init__(self, base: BaseTask) -> None:
        self.angle = dict(base.init)

    def turn(self, k: int, plane: str, way: str, degrees: Fraction) -> None:
        for i in range(1, k + 1):
            a = self.angle[i, plane] + (degrees if way == "increase" else -degrees)
            if way == "increase" and a >= 360:
                a -= 360
            elif way == "decrease" and a <= 0:
                a += 360
            self.angle[i, plane] = a


def construct(task: ir.Task, base: BaseTask, variant: Variant) -> Plan:
    """Build the witness step by step; under gravity, read the state from the validator."""
    steps: list[PlanStep] = []
    t = t0 = Fraction(0)
    horizon = _horizon(base, variant)
    kin = _Kinematics(base)
    for k, plane, goals in _order(base):
        current = kin.angle[k, plane]
        if plane == "v" and variant.level != "nog":
            pending = [s for s in steps if s.time >= t0]
            guarded = variant.level == "mcua" and base.links >= GUARDED_LINKS
            q, task = _settle(task, pending, t0, horizon, guarded)
            t = t0 = _after(q, t)
            current = task.init_values[f"(angle l{k} v)"]
        if all(g.holds(current) for g in goals):
            continue
        goal_at = _set_point(goals, base.target[k, plane], plane)
        way, degrees = _rotation(current, goal_at)
        kin.turn(k, plane, way, degrees)
        if steps and t - steps[-1].time < GAP:
            t = steps[-1].time + GAP
        t = _manipulate(steps, k, plane, way, degrees, t)
    return Plan(steps, end_time=t)


def check(tasks: dict[str, ir.Task], plan: Plan) -> dict[str, Num]:
    """Validate on every formulation; return the final angles, which must agree."""
    finals: dict[str, dict[str, Num]] = {}
    for formulation, task in tasks.items():
        report = validate(task, plan)
        if not report.valid:
            raise NoWitness(f"{formulation}: {report.describe().splitlines()[0]}")
        finals[formulation] = angles(report.final_state.values)
    first, *rest = finals.values()
    for other in rest:
        if any(compare(first[k], other[k]) != 0 for k in first):
            raise AssertionError("formulations disagree on the final configuration")
    return first


def angles(values: dict[str, Num]) -> dict[str, Num]:
    return {k: v for k, v in values.items() if k.startswith("(angle ")}
