"""The disagreement tool: VAL's verbose trace, the first difference, the suite sample."""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.disagree import compare_validators
from smtplan_amao.disagree_survey import ROOT, suite_cases
from smtplan_amao.plan import parse_plan
from smtplan_amao.val import ValUnavailable, find_validate, val_limitation
from smtplan_amao.val_trace import ValState, clusters, parse_verbose

FIX = Path(__file__).parent / "fixtures"
VALIDATOR = FIX / "validator"
PLANNER = FIX / "planner"
# everything our suite sample may show; each is explained in results/val-disagreements.md
DOCUMENTED = {
    "wrap-cascade",
    "boundary-chatter",
    "end-point-event",
    "equality-event",
    "boundary-wrap",
}

VERBOSE = """Plan Validation details
-----------------------

Checking next happening (time 8.465)
Updating (angle l1 v) (134.4) by 303.7 assignment
Updating (n) (1) by 2 increase

EVENT triggered at (time 8.465)
Triggered event (back-to-zero l2 v)
Deleting (wrap-ready l2 v)
Adding (in-use)

EVENT triggered at (time 8.4650005)
Attempt to trigger event (wrap-reset l2 v) twice
"""


def need_val() -> None:
    try:
        find_validate()
    except ValUnavailable as exc:
        pytest.skip(f"VAL is not available: {exc}")


def test_parse_verbose_blocks_updates_and_stop() -> None:
    blocks = parse_verbose(VERBOSE)
    assert [b.is_event_level for b in blocks] == [False, True, True]
    assert blocks[0].updates == {"(angle l1 v)": 303.7, "(n)": 3.0}
    assert blocks[1].events == ["(back-to-zero l2 v)"]
    assert blocks[2].stop.startswith("Attempt to trigger event (wrap-reset l2 v)")
    state = ValState({"(wrap-ready l2 v)"}, {})
    for block in blocks:
        state.apply(block)
    assert state.true == {"(in-use)"} and state.values["(n)"] == 3.0
    assert [len(g) for g in clusters(blocks, 1e-6)] == [3]


def test_val_cannot_judge_boolean_process_effects() -> None:
    assert val_limitation(ROOT / "domains" / "mcu-original.pddl")
    assert val_limitation(ROOT / "domains" / "mcu-modified.pddl") is None


def _compare(domain: Path, problem: Path, plan: Path, timeout: float = 20.0):
    return compare_validators(
        domain, problem, parse_plan(plan.read_text()), plan.name, val_timeout=timeout
    )


def test_end_point_event_is_the_first_difference() -> None:
    need_val()
    c = _compare(
        VALIDATOR / "fall-domain.pddl",
        VALIDATOR / "fall-problem.pddl",
        VALIDATOR / "fall-valid.plan",
    )
    assert (c.ours, c.val) == ("valid", "invalid") and c.disagree
    diff = c.first_difference
    assert diff is not None and diff.time == 2.0 and diff.what == "events"
    assert (diff.ours, diff.val) == ("(land)", "none")
    assert c.known() == "end-point-event"


def test_agreeing_fixture_has_no_difference() -> None:
    need_val()
    c = _compare(
        VALIDATOR / "tank-domain.pddl",
        VALIDATOR / "tank-problem.pddl",
        VALIDATOR / "tank-valid.plan",
    )
    assert c.agree and c.first_difference is None and c.known() is None


def test_wrap_cascade_found_where_val_fires_the_reverse_event() -> None:
    need_val()
    c = _compare(
        ROOT / "domains" / "nog-modified.pddl",
        ROOT / "instances" / "problems" / "modified" / "nog" / "n03-t1.pddl",
        PLANNER / "nog-n03-t1.plan",
    )
    assert (c.ours, c.val, c.known()) == ("valid", "cannot-judge", "wrap-cascade")
    diff = c.first_difference
    assert diff is not None and diff.what == "events" and "(back-to-360 l2 v)" in diff.val


def _planner_cases() -> list[tuple[Path, Path, Path]]:
    cases = []
    for plan in sorted(PLANNER.glob("*.plan")):
        variant, task = plan.stem.rsplit("-", 2)[0], "-".join(plan.stem.rsplit("-", 2)[1:])
        level = variant.split("-")[0]
        problem = ROOT / "instances" / "problems" / "modified" / variant / f"{task}.pddl"
        cases.append((ROOT / "domains" / f"{level}-modified.pddl", problem, plan))
    return cases


SAMPLE = _planner_cases() + list(suite_cases({3}, {2}))


@pytest.mark.parametrize("case", SAMPLE, ids=lambda c: f"{c[1].parent.name}-{c[2].name}")
def test_val_agrees_on_suite_sample_except_documented(case: tuple[Path, Path, Path]) -> None:
    need_val()
    c = _compare(*case, timeout=5.0)
    assert c.agree or c.known() in DOCUMENTED, c.describe()
