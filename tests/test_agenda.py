"""The goal agenda: groups of goal conjuncts reached one small search at a time."""

from __future__ import annotations

import json
from dataclasses import replace
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from smtplan_amao import ir
from smtplan_amao.agenda import goal_groups, rational_values, run_agenda, shifted
from smtplan_amao.cli import main
from smtplan_amao.encoding_config import EncodingConfig, get_preset
from smtplan_amao.errors import ExitCode, InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import Plan, PlanStep, read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.simplify import conjuncts
from smtplan_amao.validate import validate

ROOT = Path(__file__).parent.parent
AGENDA = EncodingConfig(goal_agenda=True)


def _task(domain: str, problem: str) -> ir.Task:
    return load_task(ROOT / f"domains/{domain}.pddl", ROOT / f"instances/problems/{problem}.pddl")


def _names(group: tuple[ir.Condition, ...]) -> set[str]:
    return {v for c in group for v in c.expr.variables()}


def test_groups_share_a_fluent_and_the_least_written_come_first() -> None:
    task = _task("nog-modified", "modified/nog/n12-t1")
    groups = goal_groups(task)
    assert sum(len(g) for g in groups) == 7 and len(groups) == 6
    assert _names(groups[0]) == {"(angle l11 v)"}  # moved by joints 11 and 12 only
    assert _names(groups[-1]) == {"(angle l3 v)"}  # moved by joints 3 to 12
    (window,) = [g for g in groups if len(g) == 2]  # 49.2 < angle l5 h < 62.8
    assert _names(window) == {"(angle l5 h)"}


def test_the_agenda_reaches_the_goal_in_several_searches_and_the_plan_validates() -> None:
    task = _task("nog-modified", "modified/nog/n06-t2")
    searches: list[ir.Task] = []

    def stage(part: ir.Task, limit: float | None, accept, bounds):
        searches.append(part)
        return plan_task(part, EncodingConfig(trim_plan=False), bounds=range(7))

    stages, plan = run_agenda(task, stage, lambda: None)
    assert len(stages) == len(goal_groups(task)) == len(searches) > 1
    assert plan is not None and validate(task, plan).valid
    # each search starts where the plan before it left the world
    for part, before in zip(searches[1:], stages, strict=False):
        assert part.init_true == before.report.final_state.true & set(task.atoms)
    outcome = plan_task(task, AGENDA, bounds=range(31))
    assert outcome.status == "plan" and outcome.reason.startswith("goal agenda")
    assert validate(task, outcome.plan).valid


def test_gravity_moves_the_world_between_searches_and_the_plan_still_validates() -> None:
    task = _task("mcu-modified", "modified/mcu-1/n05-t3")
    outcome = plan_task(task, AGENDA, bounds=range(31))
    assert outcome.status == "plan" and outcome.reason.startswith("goal agenda")
    assert validate(task, outcome.plan).valid


def test_a_failed_search_hands_over_to_the_complete_search() -> None:
    task = _task("nog-modified", "modified/nog/n05-t1")
    fallback = plan_task(task, replace(AGENDA, agenda_bound=0), bounds=range(31))
    default = plan_task(task, EncodingConfig(), bounds=range(31))
    assert fallback.status == default.status == "plan"
    assert not fallback.reason.startswith("goal agenda")
    assert fallback.bound == default.bound  # the least bound: the complete search's
    assert validate(task, fallback.plan).valid


def test_a_goal_of_one_group_is_left_to_the_complete_search() -> None:
    task = _task("nog-modified", "modified/nog/n03-t1")
    assert isinstance(task.goal, ir.And)
    one = replace(task, goal=task.goal.items[0])
    assert run_agenda(one, lambda part, limit, accept, bounds: None, lambda: None) == ([], None)


def test_stages_are_joined_in_time_and_irrational_states_stop_the_agenda() -> None:
    first = Plan([PlanStep(Fraction(0), "(a)")])
    second = Plan([PlanStep(Fraction(1), "(b)")])
    joined = shifted(first, second, Fraction(5, 2), Fraction(9))
    assert [(s.time, s.action) for s in joined.steps] == [(0, "(a)"), (Fraction(7, 2), "(b)")]
    assert joined.end_time == 9
    assert rational_values({"x": Fraction(1, 3), "y": 2}) == {"x": Fraction(1, 3), "y": 2}
    assert rational_values({"x": 2**0.5}) is None


def test_the_preset_switches_the_agenda_on() -> None:
    assert get_preset("agenda").goal_agenda
    assert not EncodingConfig().goal_agenda


def test_the_command_line_names_the_agenda_and_prints_a_plan_that_validates(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain = ROOT / "domains/nog-modified.pddl"
    problem = ROOT / "instances/problems/modified/nog/n06-t2.pddl"
    plan_file = tmp_path / "agenda.plan"
    args = ["plan", str(domain), str(problem), "--encoding", "agenda", "-v"]
    assert main([*args, "--plan-file", str(plan_file)]) == ExitCode.OK
    err = capsys.readouterr().err
    assert "goal agenda: " in err and " searches" in err
    task = load_task(domain, problem)
    assert validate(task, read_plan(plan_file)).valid


def test_the_json_names_the_search_of_every_bound(capsys: pytest.CaptureFixture[str]) -> None:
    domain = ROOT / "domains/nog-modified.pddl"
    problem = ROOT / "instances/problems/modified/nog/n06-t2.pddl"
    args = ["plan", str(domain), str(problem), "--encoding", "agenda", "--format", "json"]
    assert main(args) == ExitCode.OK
    data = json.loads(capsys.readouterr().out)
    searches = [b["search"] for b in data["bounds"]]
    assert searches == sorted(searches) and searches[0] == 1 and searches[-1] > 1
    assert all(b["variables"] > 0 for b in data["bounds"])  # sizes as for the default
    assert data["reason"].startswith("goal agenda")


def test_each_search_is_trimmed_on_its_own_task() -> None:
    """A search's plan may stop and start a rotation again; trimmed before the next
    search starts, the whole plan is shorter, still validates, and ends at rest (a
    removal that leaves a rotation running is refused: the next search starts there)."""
    from smtplan_amao.plan_trim import _running_at_end

    task = _task("nog-original", "original/nog/n06-t4")
    plain = plan_task(task, AGENDA, bounds=range(31))  # agenda_trim_s = 0: not trimmed
    trimmed = plan_task(task, replace(AGENDA, agenda_trim_s=1.0), bounds=range(31))
    assert plain.reason.startswith("goal agenda") and trimmed.reason.startswith("goal agenda")
    assert len(trimmed.plan.steps) < len(plain.plan.steps)
    report = validate(task, trimmed.plan)
    assert report.valid and "trim" in trimmed.timings and "trim" not in plain.timings
    assert not _running_at_end(report)  # NoG: nothing moves once the rotations stop


ONE_HAPPENING = replace(AGENDA, actions_per_happening=1, agenda_bound=0)


def _one_happening_agenda(name: str) -> tuple[ir.Task, list[str], list, Plan | None]:
    """The agenda on a fixture with searches of one happening and one action: the task,
    the goals its searches were asked, their outcomes and the joined plan."""
    fixtures = ROOT / "tests/fixtures/agenda"
    task = load_task(fixtures / f"{name}-domain.pddl", fixtures / f"{name}-problem.pddl")
    tried: list[str] = []

    def stage(part: ir.Task, limit: float | None, accept, bounds):
        tried.append(" ".join(c.name for c in conjuncts(part.goal)))
        each = replace(ONE_HAPPENING, goal_agenda=False, trim_plan=False)
        return plan_task(part, each, bounds=range(1), stage=True)

    stages, plan = run_agenda(task, stage, lambda: None)
    return task, tried, stages, plan


def test_a_group_out_of_reach_waits_for_the_others() -> None:
    """(lit) and (wired) have one writer each, so the goal's order puts (lit) first; one
    happening cannot reach it from the start, but can once (wired) holds."""
    task, tried, stages, plan = _one_happening_agenda("postpone")
    assert [g[0].name for g in goal_groups(task)] == ["(lit)", "(wired)"]
    assert tried == ["(lit)", "(wired)", "(wired) (lit)"]
    assert len(stages) == 2 and plan is not None and validate(task, plan).valid
    outcome = plan_task(task, ONE_HAPPENING, bounds=range(3))
    assert outcome.reason == "goal agenda: 2 searches" and validate(task, outcome.plan).valid


def test_the_agenda_starts_again_with_the_group_that_failed_last() -> None:
    task, tried, stages, plan = _one_happening_agenda("restart")
    assert tried == ["(closed)", "(closed) (painted)", "(painted)", "(painted) (closed)"]
    assert len(stages) == 2 and plan is not None and validate(task, plan).valid
    assert [s.action for s in plan.steps] == ["(paint)", "(close)"]


def test_a_search_is_not_asked_again_where_it_failed() -> None:
    """Once (a), (b) and (c) hold, (x) and (y) fail from that state: neither is asked
    again from there (it would fail again), and a restart's pass, which walks the same
    path at first, runs none of the searches of the pass before it again."""
    task, tried, stages, plan = _one_happening_agenda("stuck")
    assert tried == [
        "(x)",
        "(y)",
        "(a)",
        "(a) (b)",
        "(a) (b) (c)",
        "(a) (b) (c) (x)",
        "(a) (b) (c) (y)",
    ]
    assert stages == [] and plan is None


def test_a_group_that_already_holds_is_not_searched() -> None:
    """With (wired) true from the start, the search for (lit) leaves both true: no
    search is run for (wired), whether it comes first in the agenda or last."""
    fixtures = ROOT / "tests/fixtures/agenda"
    task = load_task(fixtures / "postpone-domain.pddl", fixtures / "postpone-problem.pddl")
    lit, wired = conjuncts(task.goal)
    for goal, searched in (((lit, wired), "(lit)"), ((wired, lit), "(wired) (lit)")):
        wired_first = replace(task, init_true=frozenset({"(wired)"}), goal=ir.And(goal))
        tried: list[str] = []

        def stage(part: ir.Task, limit: float | None, accept, bounds, tried: list[str] = tried):
            tried.append(" ".join(c.name for c in conjuncts(part.goal)))
            each = replace(ONE_HAPPENING, goal_agenda=False, trim_plan=False)
            return plan_task(part, each, bounds=range(2), stage=True)

        stages, plan = run_agenda(wired_first, stage, lambda: None)
        assert tried == [searched] and len(stages) == 1
        assert plan is not None and validate(wired_first, plan).valid


def test_the_search_for_a_rational_start_keeps_to_its_budget(monkeypatch) -> None:
    """After an irrational end state the world is simulated on, in sympy arithmetic
    whose single steps can take minutes: a step still running when the budget is spent
    is interrupted, and the agenda is told there is no rational start."""
    import time

    import sympy

    from smtplan_amao import agenda
    from smtplan_amao.evaluate import State
    from smtplan_amao.trace import ValidationReport

    def endless(*args, **kwargs):  # one step that does not end by itself
        time.sleep(60)

    monkeypatch.setattr(agenda, "empty_run", endless)
    monkeypatch.setattr(agenda, "RATIONAL_BUDGET_S", 0.2)
    task = _task("nog-modified", "modified/nog/n03-t1")
    irrational = State(frozenset(), {"x": sympy.sqrt(2)})
    report = ValidationReport(Plan([]), [], irrational, None, Fraction(1))
    began = time.monotonic()
    assert agenda._rational_start(task, Plan([]), report) is None
    assert time.monotonic() - began < 5


def test_a_negative_trimming_time_is_refused() -> None:
    from smtplan_amao.errors import InputError

    with pytest.raises(InputError, match="agenda_trim_s"):
        EncodingConfig(agenda_trim_s=-1)
    assert EncodingConfig(agenda_trim_s=0.5).agenda_trim_s == 0.5


def _irrational(halt: bool) -> ir.Task:
    """The fixture whose plan (go) ends in an irrational state, with or without the event
    that brings the world to rest at rational values soon after."""
    fixtures = ROOT / "tests/fixtures/agenda"
    task = load_task(fixtures / "irrational-domain.pddl", fixtures / "irrational-problem.pddl")
    if halt:
        return task
    return replace(task, events=tuple(e for e in task.events if e.name != "(halt)"))


def test_the_next_search_may_start_where_the_world_comes_to_rest() -> None:
    """After go and an end at 3/2 the state is irrational; with halt the world left to
    itself reaches x = 2, v = 0 (at an irrational instant, offered just after it), where
    the next search may start, so a search's test accepts that plan; without halt not."""
    from smtplan_amao.agenda import _Starts

    plan = Plan([PlanStep(Fraction(0), "(go)")], Fraction(3, 2))
    for halt in (True, False):
        task = _irrational(halt)
        report = validate(task, plan)
        assert report.valid and rational_values(dict(report.final_state.values)) is None
        starts = _Starts(task)
        assert starts.accept(plan, report) is halt
        if halt:
            wait, state = starts(plan, report)
            assert wait > 0 and state.values == {"(x)": 2, "(v)": 0}


def test_a_search_with_groups_after_it_ends_in_a_rational_state() -> None:
    """The one-happening plan of the fixture (go) ends after an event at sqrt(2) with
    v = sqrt(2): a search whose plans must end in a rational state excludes it and finds
    the rational plan of three happenings; without the test (the last search of an
    agenda) it is kept."""
    task = _irrational(halt=False)  # the plan's end then decides
    each = EncodingConfig(actions_per_happening=1, trim_plan=False)

    def rational(plan: Plan, report) -> bool:
        return rational_values(dict(report.final_state.values)) is not None

    last, inner = [
        plan_task(task, each, bounds=range(4), stage=True, accept=a) for a in (None, rational)
    ]
    assert [s.action for s in last.plan.steps] == ["(go)"] and last.bound == 1
    assert rational_values(dict(last.report.final_state.values)) is None
    assert [s.action for s in inner.plan.steps] == ["(prepare)", "(steady)", "(shortcut)"]
    assert rational_values(dict(inner.report.final_state.values)) is not None
    assert validate(task, inner.plan).valid and validate(task, last.plan).valid


def test_the_switch_lets_every_search_end_where_it_may(monkeypatch) -> None:
    from smtplan_amao import planner

    real, asked = planner.plan_task, []

    def spy(*args, **kwargs):  # the searches of the agenda: is their plans' end tested?
        asked.append(kwargs.get("accept") is not None)
        return real(*args, **kwargs)

    monkeypatch.setattr(planner, "plan_task", spy)
    task = _task("nog-modified", "modified/nog/n06-t2")
    for switch in (True, False):
        asked.clear()
        outcome = real(task, replace(AGENDA, agenda_rational_ends=switch), bounds=range(31))
        assert outcome.reason == f"goal agenda: {len(asked)} searches" and len(asked) > 1
        assert asked[-1] is False and set(asked[:-1]) == {switch}


def test_a_group_reading_a_fluent_without_a_value_is_searched() -> None:
    """A goal over a fluent that has no value yet does not hold (an action may assign
    it later): the agenda searches for it instead of failing on the reading."""
    from smtplan_amao.agenda import _holding
    from smtplan_amao.evaluate import State, compares_in

    task = _irrational(halt=True)
    (at_least_one,) = [c for e in task.events for c in compares_in(e.precondition)][:1]
    group = (at_least_one,)  # (>= (x) 1)
    assert _holding([group], [], State(frozenset(), {})) == []
    assert _holding([group], [], State(frozenset(), {"(x)": Fraction(2)})) == [group]


def test_the_world_after_a_plan_is_simulated_on_from_its_last_steps(monkeypatch) -> None:
    """The search for a rational start resumes the plan's own validation at its last
    steps (go at 1/2, after prepare at 0, written first) instead of simulating the plan
    again, and finds the same start as the simulation from time 0."""
    from smtplan_amao import agenda

    task = _irrational(halt=True)
    steps = [PlanStep(Fraction(1, 2), "(go)"), PlanStep(Fraction(0), "(prepare)")]
    plan = Plan(steps, Fraction(2))
    report = validate(task, plan)
    assert report.valid and rational_values(dict(report.final_state.values)) is None
    checkpoint = agenda._last_checkpoint(report)
    assert checkpoint is not None and checkpoint.instant == Fraction(1, 2)
    from smtplan_amao import encode_wait

    given, simulate = [], encode_wait.simulate

    def spy(*args, **kwargs):
        given.append(kwargs.get("resume"))
        return simulate(*args, **kwargs)

    monkeypatch.setattr(encode_wait, "simulate", spy)
    resumed = agenda._rational_start(task, plan, report)
    assert given == [checkpoint]
    monkeypatch.setattr(agenda, "_last_checkpoint", lambda report: None)
    again = agenda._rational_start(task, plan, report)
    assert resumed is not None and resumed == again
    assert resumed[1].values == {"(x)": 2, "(v)": 0}


def test_the_joined_plan_is_tidied_within_the_runs_limit(monkeypatch) -> None:
    # past the limit the alarm would end the run with a valid plan in hand
    import time

    from smtplan_amao import planner

    calls: list[float] = []

    def spy(task, plan, report, gap=Fraction(0), empty=None, deadline=None):
        calls.append(deadline)
        return plan, report

    monkeypatch.setattr(planner, "AGENDA_TIDY_S", 1000.0)
    monkeypatch.setattr(planner, "tidy_times", spy)
    task = _task("nog-modified", "modified/nog/n06-t2")
    began = time.time()
    outcome = plan_task(task, AGENDA, bounds=range(31), time_limit=60)
    assert outcome.status == "plan" and outcome.reason.startswith("goal agenda")
    assert calls[0] < began + 61  # the run's deadline is set as it starts


def test_a_search_past_its_share_of_the_time_is_stopped(monkeypatch) -> None:
    # a search's plan whose validation would run for minutes (sympy, events at irrational
    # instants) is stopped in its time box; the agenda goes on as after a time-out
    import time

    from smtplan_amao import planner

    inner = planner._plan_task
    overran: list[float] = []

    def slow(task, config, search, time_left):
        if not search.stage:
            return inner(task, config, search, time_left)
        began = time.monotonic()
        try:
            while time.monotonic() < began + 5:
                pass
        finally:
            overran.append(time.monotonic() - began)
        return inner(task, config, search, time_left)

    monkeypatch.setattr(planner, "_plan_task", slow)
    monkeypatch.setattr(planner, "STAGE_GRACE", 0.0)
    monkeypatch.setattr(planner, "STAGE_GRACE_S", 0.2)
    task = _task("nog-modified", "modified/nog/n06-t2")
    outcome = plan_task(task, AGENDA, bounds=range(31), time_limit=60)
    assert overran and all(seconds < 1 for seconds in overran)
    assert outcome.status == "plan" and not outcome.reason.startswith("goal agenda")
    assert validate(task, outcome.plan).valid


def test_without_a_deadline_a_search_keeps_to_its_open_share(monkeypatch) -> None:
    # no time limit at all: a search that would run for ever is stopped at its share,
    # and the complete search runs after the agenda (before, it waited for ever)
    import time

    from smtplan_amao import agenda, planner

    inner = planner._plan_task
    limits: list[float | None] = []

    def endless(task, config, search, time_left):
        if not search.stage:
            return inner(task, config, search, time_left)
        limits.append(time_left)
        while True:  # the time box of the search ends it
            time.sleep(0.01)

    monkeypatch.setattr(planner, "_plan_task", endless)
    monkeypatch.setattr(agenda, "OPEN_SHARE_S", 0.2)
    monkeypatch.setattr(planner, "STAGE_GRACE", 1.0)
    monkeypatch.setattr(planner, "STAGE_GRACE_S", 0.1)
    task = _task("nog-modified", "modified/nog/n03-t1")
    outcome = plan_task(task, AGENDA, bounds=range(31), time_limit=None)
    assert limits and all(limit is not None and 0 < limit <= 0.2 for limit in limits)
    assert outcome.status == "plan" and not outcome.reason.startswith("goal agenda")
    assert validate(task, outcome.plan).valid


def _searched(name: str, config: EncodingConfig) -> tuple[ir.Task, Any, list[tuple[int, int]]]:
    """A fixture planned with ``config``: the task, the outcome and the (search, bound)
    of every check."""
    fixtures = ROOT / "tests/fixtures/agenda"
    task = load_task(fixtures / f"{name}-domain.pddl", fixtures / f"{name}-problem.pddl")
    checks: list[tuple[int, int]] = []
    outcome = plan_task(
        task, config, bounds=range(3), on_bound=lambda r: checks.append((r.search, r.bound))
    )
    return task, outcome, checks


def test_a_widening_agenda_reaches_the_group_nearest_first() -> None:
    """(lit) comes first and needs two happenings from the start, one once (wired)
    holds: searches of at most one happening at first reach (wired) and then (lit);
    of two from the start, the first search reaches both."""
    two = replace(ONE_HAPPENING, agenda_bound=1, trim_plan=False)
    task, outcome, checks = _searched("postpone", replace(two, agenda_first_bound=0))
    assert checks == [(1, 0), (2, 0), (3, 0)] and validate(task, outcome.plan).valid
    task, outcome, checks = _searched("postpone", two)
    assert checks == [(1, 0), (1, 1)] and validate(task, outcome.plan).valid


def test_a_widened_search_goes_on_from_the_bound_its_proof_reached() -> None:
    """Every group needs two happenings: the searches of one fail (and the restarts ask
    none again), then the first group's search checks its second happening only."""
    config = replace(ONE_HAPPENING, agenda_bound=1, agenda_first_bound=0, trim_plan=False)
    task, outcome, checks = _searched("widen", config)
    assert checks == [(1, 0), (2, 0), (3, 1), (4, 0), (4, 1)]
    assert outcome.reason == "goal agenda: 2 searches" and validate(task, outcome.plan).valid


def test_a_first_bound_above_the_agendas_is_refused() -> None:
    with pytest.raises(InputError):
        EncodingConfig(goal_agenda=True, agenda_bound=2, agenda_first_bound=3)
    assert get_preset("agenda-widen").agenda_first_bound == 1
