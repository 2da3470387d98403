"""A goal agenda: the goal's conjuncts reached group by group, each group a small search.

Deepening pays for every happening of the plan at once, and the checks near the least
bound grow several-fold with each one. Many goals are conjunctions whose parts can be
reached one after the other (the AMAO angles of several links): the agenda (after the
goal agenda of Koehler and Hoffmann) orders the conjuncts, groups those that share a
fluent or atom, and searches for the first group, then from the state that plan leaves
for the first two groups, and so on; every search starts from the exact state the
validator reached at the end of the plan so far (the state of a PDDL+ world decides its
future), with its own waiting points, and asks for every group reached so far. The
searches are small (a few happenings each; the caller's ``stage`` may trim each plan on
its search's task before the next search starts from its end), a group that already
holds where the world was left needs none, and the plan is their concatenation,
validated as a whole on the task as written.

Order: a group written by fewer operators first (the goal on a link that fewer joints
move is reached first, and the later rotations of the joints below it leave it alone);
ties in the goal's order. The agenda is satisficing (the plan's happenings are not the
least number). A search starts from rational values: after an irrational crossing
(MCUA) the next one starts at the world's first happening with rational values (a link
that came to rest), if there is one among the next few; a search with groups after it
is given that test for its plans (the caller's ``stage`` excludes the models whose plans
fail it and asks the solver again). A group whose search fails within its bound or
its share of the time is tried again after the others, once another search has moved
the world on (from the same state, with less time, it would fail again); when the last
one fails, or every group left has failed where the world now is, the agenda starts
again with it first (a couple of times; the searches the pass before asked are not run
again). The searches' bound may widen: the whole agenda (with its restarts) at first
with each search up to a low bound, then one more (each search going on where its proof
left off, the plans found given again): a bound of two or three is where a search's
checks grow from a second to tens of seconds, and a group that needs three happenings
from the start may need one once the others are reached, or when it goes first. When the
last bound fails too, or no rational start is found, the caller runs the complete search.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace
from fractions import Fraction
from typing import Any

from . import ir
from .agenda_hold import HeldParts
from .encode_cone import cond_vars, writes
from .encode_wait import empty_run, waiting_points
from .evaluate import State, UndefinedFluent, holds
from .plan import Plan
from .simplify import conjuncts
from .timebox import Expired, timebox
from .trace import Checkpoint, ValidationReport
from .validate_prefix import checkpoint_before

RATIONAL_LOOKAHEAD = 8  # happenings of the world searched for a rational state
RATIONAL_BUDGET_S = 1.0  # ... and seconds: after irrational crossings every step of the
# world is sympy arithmetic on nested radicals, one step of which can take minutes (on
# 16 MCUA problems of 12 links, tasks 1-3 and 5, each of the 9 lookaheads that found a
# start after an irrational end took at most 0.45 s; 16 of the 30 that found none ran
# to the box, 2 s then)
MIN_SHARE_S = 2.0  # a search's least share of the time before its group is postponed
OPEN_SHARE_S = 60.0  # a search's share without a deadline: one hopeless check (hours on
# a bound of nonlinear arithmetic) must not keep the complete search from ever running
RESTARTS = 2  # times the agenda starts again with the group that failed last first
Accept = Callable[[Plan, ValidationReport], bool]  # may the next search start after it?
Bounds = tuple[int, int | None]  # a search's least bound to check and its top (None: its own)
# a search of one stage's task (task, seconds, the test its plan must pass, or None for
# the last search, the bounds to check): an Outcome
Stage = Callable[[ir.Task, float | None, Accept | None, Bounds], Any]


def goal_groups(task: ir.Task) -> list[tuple[ir.Condition, ...]]:
    """The goal's top-level conjuncts, grouped by shared variables, in agenda order."""
    items = list(conjuncts(task.goal))
    groups: list[list[int]] = []
    owner: dict[str, int] = {}  # a variable -> the group reading it
    for n, item in enumerate(items):
        joined = sorted({owner[v] for v in cond_vars(item) if v in owner})
        group = [n]
        for g in joined:
            group += groups[g]
            groups[g] = []
        groups.append(sorted(group))
        for m in group:
            for v in cond_vars(items[m]):
                owner[v] = len(groups) - 1
    live = [g for g in groups if g]
    writers = _writers(task)

    def weight(group: list[int]) -> tuple[int, int]:
        names = set().union(*(cond_vars(items[m]) for m in group))
        return len(set().union(*(writers.get(v, set()) for v in names))), group[0]

    return [tuple(items[m] for m in g) for g in sorted(live, key=weight)]


def _writers(task: ir.Task) -> dict[str, set[str]]:
    """Variable -> names of the operators that may change it."""
    out: dict[str, set[str]] = {}
    for kind, ops in (("a", task.actions), ("e", task.events), ("p", task.processes)):
        for op in ops:
            for v in writes(op):
                out.setdefault(v, set()).add(f"{kind}:{op.name}")
    return out


def stage_task(task: ir.Task, true: frozenset[str], values: dict, goal: ir.Condition) -> ir.Task:
    """``task`` started from a state (atoms, exact values) and asked for ``goal``."""
    atoms = frozenset(a for a in true if a in set(task.atoms))
    return replace(task, init_true=atoms, init_values=dict(values), goal=goal)


def rational_values(values: dict) -> dict[str, Fraction] | None:
    """The state's values if they are all rational (a stage's initial state), else None."""
    if all(isinstance(v, (Fraction, int)) for v in values.values()):
        return {k: Fraction(v) for k, v in values.items()}
    return None


def shifted(prefix: Plan, stage: Plan, offset: Fraction, end: Fraction) -> Plan:
    """``prefix`` followed by ``stage``'s steps ``offset`` later, ending at ``end``."""
    steps = [*prefix.steps, *(replace(s, time=s.time + offset, line=0) for s in stage.steps)]
    last = steps[-1].time if steps else Fraction(0)
    return Plan(steps, end if end > last else None, prefix.source)


Group = tuple[ir.Condition, ...]


def run_agenda(
    task: ir.Task,
    stage: Stage,
    time_left: Callable[[], float | None],
    tops: Sequence[int | None] = (None,),
    hold: bool = False,
) -> tuple[list, Plan | None]:
    """The stages' outcomes (each with its own plan and report), the last one reaching
    the whole goal, and their plans joined in time; ([], None) when the agenda fails
    (or the goal has a single group). A group whose search fails (no plan within its
    bound, or out of its share of the time) waits behind the others (as many times in
    all as there are groups): from the state they leave it may be near (a link whose
    goal needs its neighbours' rotations first). When the last group fails, the agenda
    starts again with it first (at most :data:`RESTARTS` times); all of it once per top
    bound of ``tops`` (None: the stage's own) while each fails. With ``hold``, each
    search lacks the actions that would move the goals reached (:mod:`agenda_hold`)."""
    groups = goal_groups(task)
    if len(groups) < 2:
        return [], None
    stage = _Remembered(stage)  # a pass after a restart walks the same path at first
    starts: dict[tuple, _Starts] = {}  # ... and its plans' starts are found once
    held = HeldParts() if hold else None  # ... and its searches' held actions
    for top in tops:  # (the searches that ended below it are given again from memory)
        order = groups
        for restart in range(RESTARTS + 1):
            again = restart < RESTARTS
            done, plan, failed = _run_order(
                task, order, stage, starts, time_left, (again, held), top
            )
            if plan is not None or failed is None:
                return done, plan
            if failed == order[0]:
                break
            order = [failed, *(g for g in order if g != failed)]
    return [], None


def _run_order(
    task: ir.Task,
    groups: list[Group],
    stage: Stage,
    starts_of: dict[tuple, _Starts],
    time_left: Callable[[], float | None],
    switches: tuple[bool, HeldParts | None],
    top: int | None,
) -> tuple[list, Plan | None, Group | None]:
    """One pass of the agenda in this order: (outcomes, plan, None) when it reaches the
    goal, else ([], None, the last group that failed, or None if another cause).
    ``switches``: whether a restart may follow; what holds the goals reached, if any."""
    again, hold = switches
    plan, offset = Plan([], None, "<agenda>"), Fraction(0)
    true, values = task.init_true, dict(task.init_values)
    done: list = []
    reached: list[Group] = []
    todo, postponed = list(groups), 0
    stale: list[Group] = []  # the groups failed since the world last moved on
    while todo:
        if (left := time_left()) is not None and left <= 0:
            return [], None, None
        for group in _holding(todo, reached, State(frozenset(true), values)):
            reached.append(group)
            todo.remove(group)
        if not todo:  # the last groups held where the world was left: no search
            plan = shifted(plan, Plan([], None), offset, offset)
            break
        goal = ir.And(tuple(c for g in [*reached, todo[0]] for c in g))
        part = stage_task(task, true, values, goal)
        key = _search_key(part)  # (holding leaves start and goal as they are)
        if hold is not None:
            part = hold(part, key, [c for g in reached for c in g], todo[0])
        # a search with groups after it must end where one can start
        starts = starts_of.setdefault(key, _Starts(part))
        accept = starts.accept if len(todo) > 1 else None
        out = stage(part, _share(left, len(todo) + (1 if again else 0)), accept, top)
        if out.status != "plan" or out.plan is None or out.report is None:
            stale.append(todo[0])
            if len(todo) == 1 or postponed == len(groups) or all(g in stale for g in todo):
                return [], None, todo[0]  # (again from the same state, with less time: futile)
            todo.append(todo.pop(0))
            postponed += 1
            continue
        report = out.report
        end = offset + Fraction(report.end_time)
        plan = shifted(plan, out.plan, offset, end)
        done.append(out)
        reached.append(todo.pop(0))
        stale = []
        if not todo:
            break
        rational = starts(out.plan, report)
        if rational is None:
            return [], None, None
        wait, state = rational
        true, values, offset = state.true, dict(state.values), end + wait
    return done, plan, None


def _holding(todo: list[Group], reached: list[Group], state: State) -> list[Group]:
    """The first groups of ``todo`` that hold in ``state`` together with those
    ``reached``: each would be a search whose goal holds at its start (its plan empty),
    so none is run. In order: a later group reached early changes every later search."""
    out: list[Group] = []
    for group in todo:
        try:
            if not holds(ir.And(tuple(c for g in [*reached, *out, group] for c in g)), state):
                break
        except UndefinedFluent:  # a fluent without a value yet: the search may assign it
            break
        out.append(group)
    return out


def _share(left: float | None, searches: int) -> float:
    """A search's time: an equal share of the time left among the ``searches`` that may
    follow (at least :data:`MIN_SHARE_S`); a last search gets all of it; without a
    deadline (``left`` None), :data:`OPEN_SHARE_S` each."""
    if left is None:
        return OPEN_SHARE_S
    if searches <= 1:
        return left
    return min(left, max(MIN_SHARE_S, left / searches))


def _search_key(part: ir.Task) -> tuple:
    """A search's start state and goal, the same in every pass that asks for it."""
    return part.init_true, frozenset(part.init_values.items()), part.goal


class _Remembered:
    """``stage``, asked once per start state and goal: its plan again, its "no plan"
    again up to the top it searched (above it, the search goes on from the next bound),
    and no search for one it ran out of time on with at least as much time as it would
    get now (the same formula and seed would fail again; a restart's pass asks the
    searches of the pass before it again)."""

    def __init__(self, stage: Stage) -> None:
        self.stage = stage
        self.seen: dict[tuple, tuple[Any, float, float]] = {}  # outcome, seconds, proven

    def __call__(
        self, part: ir.Task, limit: float | None, accept: Accept | None, top: int | None
    ) -> Any:
        key = (*_search_key(part), accept is None)
        wanted = math.inf if limit is None else limit
        high = math.inf if top is None else top
        out, had, proven = self.seen.get(key, (None, 0.0, -1.0))  # proven: no plan up to it
        if out is not None and (out.status == "plan" or high <= proven):
            return out
        if out is not None and out.status != "no-plan-in-bound" and wanted <= had:
            return out
        out = self.stage(part, limit, accept, (int(proven) + 1, top))
        if out.status == "no-plan-in-bound":
            proven = high
        self.seen[key] = (out, wanted, proven)
        return out


class _Starts:
    """Where the next search may start after each plan of one search (see
    :func:`_rational_start`), found once per plan: the search's test of its models and
    the agenda ask for the same plan, and after an irrational end it is a simulation."""

    def __init__(self, part: ir.Task) -> None:
        self.part = part
        self.found: dict[tuple, tuple[Fraction, State] | None] = {}

    def __call__(self, plan: Plan, report: ValidationReport) -> tuple[Fraction, State] | None:
        key = (tuple((s.time, s.action) for s in plan.steps), plan.end_time)
        if key not in self.found:
            self.found[key] = _rational_start(self.part, plan, report)
        return self.found[key]

    def accept(self, plan: Plan, report: ValidationReport) -> bool:
        return self(plan, report) is not None


def _rational_start(
    part: ir.Task, plan: Plan, report: ValidationReport
) -> tuple[Fraction, State] | None:
    """Where the next search may start after ``plan`` (a search's own, on ``part``):
    its end state if rational, else the first happening with rational values of the
    world left to itself after it (MCUA: a link that came to rest), as (delay after the
    plan's end, state); None if there is none among the next few, or none found within
    :data:`RATIONAL_BUDGET_S`."""
    state, end = report.final_state, Fraction(report.end_time)
    exact = rational_values(dict(state.values))
    if exact is not None:
        return Fraction(0), replace(state, values=exact)
    steps = len(report.happenings) + RATIONAL_LOOKAHEAD
    try:
        with timebox(RATIONAL_BUDGET_S):  # the simulation's own budget is per step
            later = empty_run(part, steps, plan, RATIONAL_BUDGET_S, _last_checkpoint(report))
            points = waiting_points(part, RATIONAL_LOOKAHEAD, later, after=end) if later else []
    except Expired:
        return None
    if not points:
        return None
    at, found = points[0]  # the waiting points' values are rational
    return at - end, found


def _last_checkpoint(report: ValidationReport) -> Checkpoint | None:
    """The validation's latest checkpoint, at or before the plan's last steps: the
    world after the plan is simulated on from there, not from the start again."""
    if not report.plan.steps:
        return None
    last = max(s.time for s in report.plan.steps)  # (steps in any order)
    return checkpoint_before(report, report.plan, last)
