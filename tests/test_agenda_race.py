"""Each search of a goal agenda raced against itself with another z3 seed."""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path

import pytest

from smtplan_amao import agenda_race, ir
from smtplan_amao.agenda_race import race_search
from smtplan_amao.cli import main
from smtplan_amao.encoding_config import EncodingConfig, get_preset
from smtplan_amao.errors import InputError
from smtplan_amao.outcome import Outcome
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.portfolio import available_cores
from smtplan_amao.validate import validate

ROOT = Path(__file__).parent.parent
RACED = EncodingConfig(goal_agenda=True, agenda_race_seed=1000)
two_cores = pytest.mark.skipif(available_cores() < 2, reason="a race needs two cores")


def _task(domain: str, problem: str) -> ir.Task:
    return load_task(ROOT / f"domains/{domain}.pddl", ROOT / f"instances/problems/{problem}.pddl")


def _where(config: EncodingConfig) -> Outcome:
    """A search that says which process ran it and with which seed; only the seeded
    one finds a plan, so the race's answer is that one whichever ends first."""
    status = "plan" if config.random_seed else "no-plan-in-bound"
    return Outcome(status, reason=f"{os.getpid()} {config.random_seed}")


@two_cores
def test_the_seeded_search_runs_in_a_process_of_its_own_and_its_plan_wins() -> None:
    out = race_search(RACED, "z3", _where)
    pid, seed = out.reason.split()
    assert out.status == "plan" and seed == "1000" and int(pid) != os.getpid()


def test_without_a_seed_the_search_runs_here_once() -> None:
    calls: list[Outcome] = []

    def run(config: EncodingConfig) -> Outcome:
        calls.append(_where(config))
        return calls[-1]

    out = race_search(replace(RACED, agenda_race_seed=0), "z3", run)
    assert len(calls) == 1 and out.reason == f"{os.getpid()} 0"


@pytest.mark.parametrize("why", ["one core", "no seeds"])
def test_one_core_or_a_back_end_without_seeds_searches_here(monkeypatch, why: str) -> None:
    if why == "one core":
        monkeypatch.setattr(agenda_race, "available_cores", lambda: 1)
    backend = "z3" if why == "one core" else "pysmt"
    out = race_search(RACED, backend, _where)
    assert out.reason == f"{os.getpid()} 0" and out.status == "no-plan-in-bound"


def test_a_negative_race_seed_is_refused() -> None:
    with pytest.raises(InputError, match="agenda_race_seed"):
        EncodingConfig(agenda_race_seed=-1)


@two_cores
def test_the_raced_agenda_plans_under_gravity_and_the_plan_validates() -> None:
    task = _task("mcu-modified", "modified/mcu-1/n05-t3")
    outcome = plan_task(task, RACED, bounds=range(31))
    assert outcome.status == "plan" and outcome.reason.startswith("goal agenda")
    assert validate(task, outcome.plan).valid


@two_cores
def test_inside_a_portfolio_each_member_searches_alone(tmp_path: Path) -> None:
    # a portfolio's members are daemonic processes, which may start none of their own
    plan_file = tmp_path / "plan.txt"
    problem = ROOT / "instances/problems/modified/nog/n05-t2.pddl"
    args = ["plan", str(ROOT / "domains/nog-modified.pddl"), str(problem)]
    both = "agenda-stage-race,agenda-stage-race"  # (another preset's plan could win)
    code = main([*args, "--encoding", both, "--plan-file", str(plan_file)])
    assert code == 0
    task = load_task(ROOT / "domains/nog-modified.pddl", problem)
    assert validate(task, read_plan(plan_file)).valid


def test_the_preset_races_every_search() -> None:
    config = get_preset("agenda-stage-race")
    assert config.goal_agenda and config.agenda_race_seed == 1000
