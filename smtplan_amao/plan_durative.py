"""Plans with durative actions: ``t: (A args) [d]`` to and from the compiled steps.

A durative action ``A`` is compiled (:mod:`smtplan_amao.read_durative`) into the actions
``A@start`` and ``A@end``. A plan in PDDL 2.1 form names ``A`` with its duration; the
validator unfolds it into ``A@start`` at ``t`` and ``A@end`` at ``t + d``, and the
planner folds its compiled steps back, pairing each start with the next end of the
same ground action (one ground action never overlaps itself).
"""

from __future__ import annotations

from . import ir
from .errors import InputError, Position
from .plan import Plan, PlanStep

START, END = "@start", "@end"


def _split(action: str) -> tuple[str, str]:
    name, _, rest = action.strip("()").partition(" ")
    return name, rest


def _join(name: str, rest: str) -> str:
    return f"({name} {rest})" if rest else f"({name})"


def durative_names(task: ir.Task) -> set[str]:
    """Names ``A`` of the durative actions compiled into ``task``."""
    names = {_split(a.name)[0] for a in task.actions}
    bases = {n[: -len(START)] for n in names if n.endswith(START)}
    return {b for b in bases if b + END in names}


def unfold(plan: Plan, durative: set[str]) -> Plan:
    """Each step ``(A args) [d]`` of a durative ``A`` as its start and end steps."""
    if not durative:
        return plan
    spelt = {d.lower(): d for d in durative}  # the task's spelling of a plan's name
    steps: list[PlanStep] = []
    for step in plan.steps:
        name, rest = _split(step.action)
        name = name if name in durative else spelt.get(name.lower(), name)
        if name not in durative:
            steps.append(step)
            continue
        if step.duration is None:
            where = Position(plan.source, step.line, 1) if step.line else None
            raise InputError(
                f"durative action {step.action} without a duration",
                where,
                ("plan",),
                expected="t: (A args) [duration]",
                found=step.action,
            )
        steps.append(PlanStep(step.time, _join(name + START, rest), None, step.line))
        steps.append(PlanStep(step.time + step.duration, _join(name + END, rest), None, step.line))
    steps.sort(key=lambda s: s.time)  # stable: file order within an instant
    return Plan(steps=steps, end_time=plan.end_time, source=plan.source)


def fold(plan: Plan) -> Plan:
    """Compiled start/end pairs back into ``(A args) [d]`` steps, at the start's place."""
    steps: list[PlanStep | None] = list(plan.steps)
    for i, step in enumerate(plan.steps):
        name, rest = _split(step.action)
        if not name.endswith(START):
            continue
        base = name[: -len(START)]
        partner = _join(base + END, rest)
        for j in range(i + 1, len(plan.steps)):
            if steps[j] is not None and plan.steps[j].action == partner:
                steps[i] = PlanStep(step.time, _join(base, rest), plan.steps[j].time - step.time)
                steps[j] = None
                break
    kept = [s for s in steps if s is not None]
    # the end stays where it was: a plan ending at its last end step says so only
    # through that step, which folding removes
    return Plan(steps=kept, end_time=plan.end(), source=plan.source)
