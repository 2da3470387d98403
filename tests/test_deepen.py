"""Deepening: incremental and fresh solvers, z3 and pysmt, presets: the same verdicts."""

from __future__ import annotations

from pathlib import Path

import pytest

from smtplan_amao.backend_registry import make_backend
from smtplan_amao.deepen import deepen
from smtplan_amao.encode_happening import HappeningEncoder
from smtplan_amao.encoding_config import EncodingConfig, load_preset, presets
from smtplan_amao.errors import InputError
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task

FIX = Path(__file__).parent / "fixtures" / "validator"
ROOT = Path(__file__).parent.parent
NO_WRAP = EncodingConfig(wrap_in_interval=False)  # every wrap is a happening
PROBLEMS = [("tank", "tank"), ("angle", "angle"), ("fall", "fall"), ("cascade", "cascade")]


def verdicts(domain: str, problem: str, backend: str, config: EncodingConfig) -> list[str]:
    task = load_task(FIX / f"{domain}-domain.pddl", FIX / f"{problem}-problem.pddl")
    enc = HappeningEncoder(task, config, make_backend(backend, config.tactics))
    return [r.result for r in deepen(enc, range(0, 4), None).records]


@pytest.mark.parametrize(("domain", "problem"), PROBLEMS)
def test_backends_and_incrementality_agree(domain: str, problem: str) -> None:
    base = verdicts(domain, problem, "z3", EncodingConfig())
    assert base[-1] == "sat"
    assert verdicts(domain, problem, "pysmt", EncodingConfig()) == base
    assert verdicts(domain, problem, "yices", EncodingConfig()) == base
    tactics = EncodingConfig(eliminate_unconstrained=True)
    assert verdicts(domain, problem, "z3", tactics) == base
    assert verdicts(domain, problem, "z3", EncodingConfig(incremental=False)) == base


def test_step_skips_bounds() -> None:
    task = load_task(FIX / "angle-domain.pddl", FIX / "angle-problem.pddl")
    enc = HappeningEncoder(task, NO_WRAP, make_backend("z3"))  # a plan from bound 2 on
    result = deepen(enc, range(1, 10, 3), None)
    assert [r.bound for r in result.records] == [1, 4]
    assert result.status == "sat" and result.bound == 4


def test_every_preset_loads_and_solves_the_tank() -> None:
    registry = presets()
    assert {"default", "one-action", "fresh-solver", "deep-cascade"} <= set(registry)
    task = load_task(FIX / "tank-domain.pddl", FIX / "tank-problem.pddl")
    for name, config in registry.items():
        out = plan_task(task, config, bounds=range(0, 4))
        assert out.status == "plan" and out.report is not None and out.report.valid, name


def test_unknown_preset_key_is_an_input_error(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("actions_per_happening = 2\nspeed = 'fast'\n")
    with pytest.raises(InputError, match="unknown keys"):
        load_preset(path)


def test_z3_options_come_from_a_toml_table_and_unknown_ones_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "opts.toml"
    path.write_text('[z3_options]\n"arith.propagation_mode" = 2\nrelevancy = 0\n')
    config = load_preset(path)
    assert config.z3_options == (("arith.propagation_mode", 2), ("relevancy", 0))
    task = load_task(FIX / "tank-domain.pddl", FIX / "tank-problem.pddl")
    assert plan_task(task, config, bounds=range(0, 4)).status == "plan"
    path.write_text('[z3_options]\n"arith.no_such_switch" = 2\n')
    with pytest.raises(InputError, match="no_such_switch"):
        plan_task(task, load_preset(path), bounds=range(0, 4))


def test_empty_deepening_range_is_no_plan() -> None:
    task = load_task(FIX / "angle-domain.pddl", FIX / "angle-problem.pddl")
    out = plan_task(task, NO_WRAP, bounds=range(0, 2))  # its wrap needs a happening
    assert out.status == "no-plan-in-bound" and out.plan is None


def test_restarts_give_the_same_verdicts() -> None:
    # every check times out at first
    config = EncodingConfig(restarts="always", restart_base_s=0.001)
    for domain, problem in PROBLEMS:
        assert verdicts(domain, problem, "z3", config) == verdicts(
            domain, problem, "z3", EncodingConfig()
        )
    task = load_task(FIX / "tank-domain.pddl", FIX / "tank-problem.pddl")
    out = plan_task(task, config, bounds=range(0, 4))
    assert out.status == "plan" and out.report.valid


def test_pysmt_ignores_restarts() -> None:
    config = EncodingConfig(restarts="always", restart_base_s=0.001)
    assert verdicts("tank", "tank", "pysmt", config) == verdicts("tank", "tank", "z3", config)


def test_the_tactics_follow_the_switches() -> None:
    assert EncodingConfig().tactics == ("simplify", "propagate-values", "solve-eqs")
    assert EncodingConfig(eliminate_unconstrained=True).tactics[-1] == "elim-uncnstr"
    assert EncodingConfig(solver_preprocess=False, eliminate_unconstrained=True).tactics == ()
    assert make_backend("z3", ("simplify",)).tactics == ("simplify",)


def test_a_timed_out_check_restarts_with_a_new_seed() -> None:
    from smtplan_amao.deepen import check_with_restarts

    task = load_task(FIX / "angle-domain.pddl", FIX / "angle-problem.pddl")
    config = EncodingConfig(restarts="always", restart_base_s=1.0)
    enc = HappeningEncoder(task, config, make_backend("z3", True))
    while len(enc.happenings) <= 2:
        enc.extend()
    calls: list[float | None] = []
    check = enc.b.check

    def slow_first(assumptions, timeout_s):  # the first check "times out"
        calls.append(timeout_s)
        if len(calls) == 1:
            enc.b.reason = "timeout"
            return "unknown"
        return check(assumptions, timeout_s)

    enc.b.check = slow_first
    assert check_with_restarts(enc, enc.end_literal(2), None) == "sat"
    assert enc.b.seed == 1 and calls[1] == 2 * calls[0]


def test_default_restarts_only_nonlinear_tasks() -> None:
    from smtplan_amao.deepen import _restarting

    linear = load_task(FIX / "tank-domain.pddl", FIX / "tank-problem.pddl")
    falling = load_task(FIX / "fall-domain.pddl", FIX / "fall-problem.pddl")
    assert linear.flow_kind() == "constant" and falling.flow_kind() != "constant"
    for task, expected in ((linear, False), (falling, True)):
        enc = HappeningEncoder(task, EncodingConfig(), make_backend("z3", True))
        assert _restarting(enc) is expected


SIZED = [
    FIX / "tank",
    FIX / "flag-fight",
    FIX.parent / "planner" / "original-mcu-0.5-n03-t1",  # process flags, wraps, gravity
    FIX.parent / "planner" / "modified-mcua-0.5-n03-t1",  # chained flows
]


@pytest.mark.parametrize("backend", ["z3", "pysmt"])
@pytest.mark.parametrize("case", SIZED, ids=lambda p: p.name)
def test_formula_size_counts_the_variables_a_walk_of_the_formula_finds(
    case: Path, backend: str
) -> None:
    """``size()`` counts the variables the encoder made instead of walking the formula
    at every bound (which cost 40% of a run): the two agree, bound after bound."""
    if case.parent.name == "planner":  # a suite problem: formulation-level-...
        formulation, level = case.name.split("-")[:2]
        domain = ROOT / "domains" / f"{level}-{formulation}.pddl"
        task = load_task(domain, case.parent / f"{case.name}.pddl")
    else:
        task = load_task(f"{case}-domain.pddl", f"{case}-problem.pddl")
    enc = HappeningEncoder(task, EncodingConfig(), make_backend(backend))
    for n in range(3):
        while len(enc.happenings) <= n:
            enc.extend()
        enc.end_literal(n)
        assert enc.b.size()[0] == enc.b.walked_size() > 0


class _TimedBackend:
    """A solver that needs ``needed`` seconds: a shorter budget times out."""

    can_reseed = True

    def __init__(self, needed: float) -> None:
        self.needed, self.budgets, self.reason = needed, [], ""

    def check(self, assumptions, timeout_s):
        self.budgets.append(timeout_s)
        self.reason = "timeout" if timeout_s < self.needed else ""
        return "unknown" if self.reason else "sat"

    def reseed(self, seed: int) -> None:
        pass


@pytest.mark.parametrize(
    ("scale", "previous", "budgets"),
    [
        (0.0, 3.0, [2.0, 4.0, 8.0]),  # absolute: 2 s, doubling
        (10.0, 3.0, [30.0]),  # ten times the previous bound's 3 s: no restart
        (10.0, 0.1, [2.0, 4.0, 8.0]),  # never below restart_base_s
        (10.0, None, [2.0, 4.0, 8.0]),  # the first bound
    ],
)
def test_restart_budget_grows_with_the_previous_bound(scale, previous, budgets) -> None:
    from types import SimpleNamespace

    from smtplan_amao.deepen import check_with_restarts

    backend = _TimedBackend(needed=7.0)
    enc = SimpleNamespace(
        b=backend,
        config=EncodingConfig(restarts="always", restart_scale=scale),
        task=SimpleNamespace(flow_kind=lambda: "polynomial"),
    )
    assert check_with_restarts(enc, None, None, previous) == "sat"
    assert backend.budgets == budgets


class _Timed:
    """A back end whose bound ``n`` answers ``answers[n]`` given at least ``need[n]`` s."""

    can_reseed = False

    def __init__(self, need: dict[int, float], answers: dict[int, str]) -> None:
        self.need, self.answers, self.reason = need, answers, ""
        self.calls: list[tuple[int, float | None]] = []

    def check(self, lits: list[int], timeout_s: float | None) -> str:
        (n,) = lits
        self.calls.append((n, timeout_s))
        if timeout_s is not None and timeout_s < self.need[n]:
            self.reason = "timeout"
            return "unknown"
        self.reason = ""
        return self.answers[n]


class _Layers:
    """Just the layers and goal literals of an encoder (the literal is the bound)."""

    def __init__(self, b: _Timed, config: EncodingConfig) -> None:
        self.b, self.config, self.happenings = b, config, []

    def extend(self) -> None:
        self.happenings.append(None)

    def end_literal(self, n: int) -> int:
        return n


HARD_REFUTATION = ({0: 0, 1: 0, 2: 100, 3: 3}, {0: "unsat", 1: "unsat", 2: "unsat", 3: "sat"})


def test_lookahead_finds_the_next_bound_while_the_lower_one_is_still_open() -> None:
    config = EncodingConfig(lookahead=1, lookahead_base_s=1, restarts="off")
    b = _Timed(*HARD_REFUTATION)
    result = deepen(_Layers(b, config), range(0, 6), None)
    assert (result.status, result.bound, result.open_below) == ("sat", 3, [2])
    # slices of 1, 2, 4 s per bound, taking turns; bound 3 answers in its 4 s slice
    assert b.calls == [(0, 1), (1, 1), (2, 1), (3, 1), (2, 2), (3, 2), (2, 4), (3, 4)]
    assert [(r.bound, r.result) for r in result.records] == [(0, "unsat"), (1, "unsat"), (3, "sat")]


def test_without_lookahead_every_bound_is_refuted_in_order() -> None:
    b = _Timed(*HARD_REFUTATION)
    result = deepen(_Layers(b, EncodingConfig(restarts="off")), range(0, 6), None)
    assert (result.status, result.bound, result.open_below) == ("sat", 3, [])
    assert [n for n, _ in b.calls] == [0, 1, 2, 3]


def test_lookahead_refutes_every_bound_when_there_is_no_plan() -> None:
    config = EncodingConfig(lookahead=2, lookahead_base_s=1, restarts="off")
    b = _Timed({n: 2.5 for n in range(5)}, {n: "unsat" for n in range(5)})
    result = deepen(_Layers(b, config), range(0, 5), None)
    assert result.status == "unsat" and sorted(r.bound for r in result.records) == list(range(5))
