"""Our validator against VAL on one plan, and the first point where they differ.

Both validators run on (domain, problem, plan); VAL with ``-v``. When their verdicts
differ (VAL's cannot-judge included), VAL's verbose trace
(:mod:`smtplan_amao.val_trace`) is replayed from our initial state and walked instant
by instant (VAL's actions at one time point are spaced by its tolerance, so the blocks
closer than twice the spacing of the plan form one instant) against our trace. At
each instant it compares, in this order: the events fired, where VAL stopped (and
why) or we stopped, the true atoms and the numeric values (tolerance ``VALUE_TOL``
relative, VAL prints about 10 digits). An instant at which we fire events and VAL has
no happening is a difference too. If the traces agree to the end, the difference is
the goal. ``python -m smtplan_amao.disagree DOMAIN PROBLEM PLAN`` prints one case.
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from dataclasses import asdict, dataclass
from fractions import Fraction
from pathlib import Path

from . import ir
from .evaluate import State
from .pipeline import load_task
from .plan import Plan, parse_plan
from .roots import to_float
from .simstep import state_at
from .trace import Happening, ValidationReport
from .val import DEFAULT_TOLERANCE, ValVerdict, validate_with_val
from .val_trace import ValBlock, ValState, clusters, parse_verbose
from .validate import validate

VALUE_TOL = 1e-6

# documented differences of semantics (results/val-disagreements.md): name, test
KNOWN = {
    "boolean-process-effects": "VAL silently ignores processes with Boolean effects",
    "bare-effect": "Problem in domain definition!",
    "wrap-cascade": "Attempt to trigger event",
    "boundary-chatter": "VAL timed out",
    "end-point-event": "",
}


@dataclass
class Difference:
    time: float
    what: str  # events, val-stopped, ours-stopped, atoms, values, goal
    ours: str
    val: str

    def describe(self) -> str:
        return f"t={self.time:g} {self.what}: ours {self.ours}; VAL {self.val}"


@dataclass
class Comparison:
    domain: str
    problem: str
    plan: str
    ours: str  # valid / invalid
    ours_reason: str
    val: str  # valid / invalid / cannot-judge
    val_reason: str
    end_time: float = 0.0
    first_difference: Difference | None = None

    @property
    def agree(self) -> bool:
        return self.ours == self.val

    @property
    def disagree(self) -> bool:
        """Both judged, differently (VAL's cannot-judge is neither agreement nor this)."""
        return self.val != "cannot-judge" and self.ours != self.val

    def describe(self) -> str:
        head = f"{self.problem} / {self.plan}: ours {self.ours}, VAL {self.val}"
        head += f" ({self.val_reason})" if self.val_reason else ""
        if self.first_difference is None:
            return head
        return head + "\n  first difference: " + self.first_difference.describe()

    def to_json(self) -> dict:
        return {**asdict(self), "known": self.known()}

    def known(self) -> str | None:
        """The documented difference this case is, or None (agreement, or unexplained)."""
        if self.agree:
            return None
        for name, marker in KNOWN.items():
            if marker and self.val == "cannot-judge" and self.val_reason.startswith(marker):
                return name
        diff = self.first_difference
        if self.ours != "valid" or self.val != "invalid" or diff is None:
            return None
        if diff.what == "events" and "(back-to-" in diff.val and "(back-to-" not in diff.ours:
            return "boundary-wrap"  # VAL wraps a link resting at 0/360, then a mutex
        at_end = abs(diff.time - self.end_time) < 1e-6 * (1 + self.end_time)
        if diff.what == "events" and diff.val == "none" and at_end:
            return "end-point-event"
        if diff.what == "events" and "(reset-speed" in diff.ours and diff.val == "none":
            return "equality-event"  # VAL misses (= (angle ?l v) 180) reached by the flow
        return None


def compare_validators(
    domain: str | Path,
    problem: str | Path,
    plan: Plan,
    plan_name: str = "<plan>",
    tolerance: Fraction = DEFAULT_TOLERANCE,
    val_timeout: float = 60.0,
) -> Comparison:
    """Both verdicts on ``plan``; the first difference when they disagree."""
    task = load_task(str(domain), str(problem))
    report = validate(task, plan)
    verdict = validate_with_val(domain, problem, plan, tolerance, val_timeout)
    ours = "valid" if report.valid else "invalid"
    reason = "" if report.failure is None else report.failure.message
    comparison = Comparison(
        str(domain),
        str(problem),
        plan_name,
        ours,
        reason,
        verdict.verdict,
        verdict.reason,
        to_float(report.end_time),
    )
    if not comparison.agree and "Plan Validation details" in verdict.output:
        comparison.first_difference = first_difference(task, report, verdict, plan, tolerance)
    return comparison


def first_difference(
    task: ir.Task, report: ValidationReport, verdict: ValVerdict, plan: Plan, tolerance: Fraction
) -> Difference | None:
    """The earliest instant at which VAL's trace and ours differ (None: they don't)."""
    blocks = parse_verbose(verdict.output)
    spread = max((len(s) for _, s in plan.happenings()), default=1)
    gap = float(tolerance) * (spread + 1)
    val_state = ValState(set(task.init_true), {k: float(v) for k, v in task.init_values.items()})
    matched: set[int] = set()
    for group in clusters(blocks, gap):
        ours = _ours_near(report.happenings, group[0].time - gap, group[-1].time + gap)
        missed = _unmatched_events(report.happenings, matched, group[0].time - gap)
        if missed is not None:
            return missed
        matched |= {id(h) for h in ours}
        for block in group:
            val_state.apply(block)
        found = _compare_instant(task, report, group, ours, val_state)
        if found is not None:
            return found
    return _after_val(report, matched, verdict)


def _ours_near(happenings: list[Happening], low: float, high: float) -> list[Happening]:
    return [h for h in happenings if low <= to_float(h.time) <= high]


def _unmatched_events(
    happenings: list[Happening], matched: set[int], before: float
) -> Difference | None:
    """Our first happening with events, before ``before``, that VAL did not have."""
    for h in happenings:
        if id(h) not in matched and h.events and to_float(h.time) < before:
            return Difference(
                to_float(h.time), "events", _events(Counter(h.events)), "no happening"
            )
    return None


def _compare_instant(
    task: ir.Task,
    report: ValidationReport,
    group: list[ValBlock],
    ours: list[Happening],
    val_state: ValState,
) -> Difference | None:
    time = group[-1].time
    our_events = Counter(e for h in ours for e in h.events)
    val_events = Counter(e for b in group for e in b.events)
    if our_events != val_events:
        return Difference(time, "events", _events(our_events), _events(val_events))
    stop = next((b.stop for b in group if b.stop), "")
    failure = report.failure
    failed_here = (
        failure is not None
        and failure.kind != "goal"
        and ours
        and ours[-1] is report.happenings[-1]
    )
    if stop or failed_here:
        if stop and failed_here:
            return None
        ours_text = failure.message if failed_here and failure else "goes on"
        return Difference(
            time, "ours-stopped" if failed_here else "val-stopped", ours_text, stop or "goes on"
        )
    state = ours[-1].state if ours else state_at(task, report.happenings, Fraction(repr(time)))
    return _compare_states(time, state, val_state)


def _compare_states(time: float, ours: State, val: ValState) -> Difference | None:
    if set(ours.true) != val.true:
        only_ours, only_val = sorted(set(ours.true) - val.true), sorted(val.true - set(ours.true))
        return Difference(
            time, "atoms", "true " + " ".join(only_ours), "true " + " ".join(only_val)
        )
    for name in sorted(val.values):
        mine = to_float(ours.values[name]) if name in ours.values else None
        theirs = val.values[name]
        if mine is None or abs(mine - theirs) > VALUE_TOL * (1 + abs(theirs)):
            return Difference(time, "values", f"{name} = {mine}", f"{name} = {theirs:.10g}")
    return None


def _after_val(report: ValidationReport, matched: set[int], verdict: ValVerdict) -> Difference:
    """VAL's trace ended without a difference: our later events, or the goal."""
    rest = _unmatched_events(report.happenings, matched, float("inf"))
    if rest is not None:
        return rest
    end = to_float(report.end_time)
    ours = "goal holds" if report.valid else (report.failure.message if report.failure else "")
    return Difference(end, "goal", ours, verdict.reason)


def _events(counts: Counter[str]) -> str:
    return " ".join(sorted(counts.elements())) or "none"


def main(argv: list[str]) -> int:
    domain, problem, plan_path = argv[:3]
    plan = parse_plan(Path(plan_path).read_text(), plan_path)
    comparison = compare_validators(domain, problem, plan, plan_path)
    print(comparison.describe() if "--json" not in argv else json.dumps(comparison.to_json()))
    return 0 if comparison.agree else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
