"""The committed AMAO suite: problems parse, witnesses validate, files regenerate exactly."""

from __future__ import annotations

import csv
import filecmp
from dataclasses import replace
from fractions import Fraction
from functools import cache
from pathlib import Path

import pytest

from smtplan_amao import ir
from smtplan_amao.amao_generate import Grid, draw_task, generate_suite
from smtplan_amao.amao_problem import Variant, decimal, problem_text
from smtplan_amao.amao_witness import angles
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.validate import validate

ROOT = Path(__file__).resolve().parent.parent
SUITES = {
    name: path
    for name, path in (("default", ROOT / "instances"), ("scaling", ROOT / "instances" / "scaling"))
    if (path / "manifest.csv").exists()
}
COMMITTED = Grid()  # the committed default suite: the paper's grid
SCALING = Grid(
    links=(16, 20, 24, 32),
    nog=True,
    mcu=(Fraction(1, 2),),
    mcua=(),  # MCUA at 16+ links: exact witness simulation is too slow (instances/README.md)
    formulations=("modified",),
)


def _rows(suite: str) -> list[dict[str, str]]:
    with open(SUITES[suite] / "manifest.csv", newline="") as f:
        return list(csv.DictReader(f))


ALL = [(s, r) for s in SUITES for r in _rows(s)]
SAMPLE = [x for x in ALL if int(x[1]["links"]) <= 3] + ALL[7::53]


def _id(item: tuple[str, dict]) -> str:
    return f"{item[0]}:{item[1]['problem']}"


@cache
def _task(suite: str, problem: str, domain: str) -> ir.Task:
    return load_task(ROOT / domain, SUITES[suite] / problem)


def _check(item: tuple[str, dict]) -> None:
    suite, row = item
    task = _task(suite, row["problem"], row["domain"])
    report = validate(task, read_plan(SUITES[suite] / row["witness"]))
    assert report.valid, report.describe()


def test_default_grid_is_the_papers() -> None:
    rows = _rows("default")
    assert len(rows) == 60 * len(COMMITTED.links) and len({r["problem"] for r in rows}) == len(rows)
    assert {r["links"] for r in rows} == {str(n) for n in COMMITTED.links}
    assert len(Grid().variants()) * len(Grid().formulations) * 5 * len(Grid().links) == 480
    assert {(r["gravity"], r["speed_g"], r["accel_g"]) for r in rows} == {
        ("nog", "", ""),
        ("mcu", "0.1", ""),
        ("mcu", "0.5", ""),
        ("mcu", "1", ""),
        ("mcua", "", "0.1"),
        ("mcua", "", "0.5"),
    }


@pytest.mark.parametrize("item", SAMPLE, ids=_id)
def test_sample_witness_validates(item: tuple[str, dict]) -> None:
    _check(item)


@pytest.mark.slow
@pytest.mark.parametrize("item", ALL, ids=_id)
def test_every_witness_validates(item: tuple[str, dict]) -> None:
    _check(item)


def _pairs(items: list) -> list[tuple[dict, dict]]:
    rows = [r for s, r in items if s == "default" and r["formulation"] == "original"]
    by_problem = {r["problem"]: r for r in _rows("default")}
    return [(r, by_problem[r["problem"].replace("/original/", "/modified/")]) for r in rows]


def _agree(original: dict, modified: dict) -> None:
    assert original["witness"] == modified["witness"]
    plan = read_plan(SUITES["default"] / original["witness"])
    finals = []
    for row in (original, modified):
        report = validate(_task("default", row["problem"], row["domain"]), plan)
        assert report.valid, report.describe()
        finals.append(angles(report.final_state.values))
    assert finals[0] == finals[1]


@pytest.mark.parametrize("pair", _pairs(SAMPLE), ids=lambda p: p[0]["problem"])
def test_sample_formulations_agree(pair: tuple[dict, dict]) -> None:
    _agree(*pair)


@pytest.mark.slow
@pytest.mark.parametrize("pair", _pairs(ALL), ids=lambda p: p[0]["problem"])
def test_every_formulation_pair_agrees(pair: tuple[dict, dict]) -> None:
    _agree(*pair)


@pytest.mark.parametrize("item", SAMPLE[:: max(1, len(SAMPLE) // 6)], ids=_id)
def test_changed_goal_invalidates_witness(item: tuple[str, dict]) -> None:
    suite, row = item
    task = _task(suite, row["problem"], row["domain"])
    first, *rest = task.goal.items
    flipped = ir.Compare("<" if first.op == ">" else ">", first.expr)
    plan = read_plan(SUITES[suite] / row["witness"])
    assert validate(task, plan).valid
    report = validate(replace(task, goal=ir.And((flipped, *rest))), plan)
    assert not report.valid and report.failure.kind == "goal"


def test_same_base_task_for_every_variant() -> None:
    task = draw_task(2024, 5, 1, 0)
    texts = [problem_text(task, v, "modified") for v in Grid().variants()]
    goals = {t[t.index("(:goal") :] for t in texts}
    inits = {"\n".join(x for x in t.splitlines() if "(angle" in x) for t in texts}
    assert len(goals) == 1 and len(inits) == 1
    assert {g.plane for g in task.goals} == {"h", "v"}
    assert all(g.op in "<>" and g.link < 5 for g in task.goals)


def test_decimal_is_exact() -> None:
    assert [decimal(Fraction(x)) for x in ("0.1", "360", "-2.05", "1/8")] == [
        "0.1",
        "360",
        "-2.05",
        "0.125",
    ]
    with pytest.raises(ValueError):
        decimal(Fraction(1, 3))


def _same_tree(generated: Path, committed: Path, grid: Grid) -> None:
    rows = {r["problem"]: r for r in csv.DictReader(open(generated / "manifest.csv"))}
    committed_rows = {r["problem"]: r for r in csv.DictReader(open(committed / "manifest.csv"))}
    assert rows and all(committed_rows[p] == r for p, r in rows.items())
    for row in rows.values():
        for key in ("problem", "witness"):
            assert filecmp.cmp(generated / row[key], committed / row[key], shallow=False)


def test_regenerating_a_subset_reproduces_committed_files(tmp_path: Path) -> None:
    grid = Grid(links=(3,), tasks=3)  # all variants: a redraw depends on every variant
    generate_suite(grid, tmp_path)
    _same_tree(tmp_path, SUITES["default"], grid)


@pytest.mark.slow
@pytest.mark.parametrize("suite", ["default", "scaling"])
def test_regenerating_everything_reproduces_committed_files(tmp_path: Path, suite: str) -> None:
    if suite not in SUITES:
        pytest.skip(f"suite {suite} is not committed")
    grid = COMMITTED if suite == "default" else SCALING
    generate_suite(grid, tmp_path, jobs=2)
    for name in ("manifest.csv", "redraws.csv"):
        assert (tmp_path / name).read_bytes() == (SUITES[suite] / name).read_bytes()
    _same_tree(tmp_path, SUITES[suite], grid)


def test_variant_names() -> None:
    assert Variant("mcu", Fraction(1)).name == "mcu-1"
    assert Variant("mcua", Fraction(1, 2)).name == "mcua-0.5"
