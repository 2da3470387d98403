"""Trajectories from the exact simulation: happenings, samples, failure, formats, CLI."""

import csv
import io
import json
from fractions import Fraction

import pytest

from smtplan_amao.cli import main
from smtplan_amao.errors import ExitCode
from smtplan_amao.kinematics import discover_chain
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.trajectory import build, sample_times, to_csv, to_json
from smtplan_amao.validate import state_at, validate

from .conftest import FIXTURES

SHOW = FIXTURES / "show"
DOMAIN, PROBLEM = str(SHOW / "amao3-domain.pddl"), str(SHOW / "amao3-problem.pddl")
VALID, INVALID = str(SHOW / "amao3-valid.plan"), str(SHOW / "amao3-invalid.plan")


@pytest.fixture(scope="module")
def task():
    return load_task(DOMAIN, PROBLEM)


def run(task, plan, step=None):
    report = validate(task, read_plan(plan))
    return report, build(task, report, discover_chain(task), step)


def test_rows_at_happenings_equal_validator_states(task):
    report, traj = run(task, VALID)
    assert report.valid
    assert [r.time for r in traj.rows] == [h.time for h in report.happenings]
    for row, h in zip(traj.rows, report.happenings, strict=True):
        assert row.kind == "happening" and row.state == h.state
        assert traj.angles(row) == traj.chain.angles(h.state.values)


def test_samples_equal_state_at_and_hand_values(task):
    report, traj = run(task, VALID, Fraction(1, 3))
    samples = [r for r in traj.rows if r.kind == "sample"]
    assert [r.time for r in samples] == [Fraction(k, 3) for k in range(1, 12) if k != 3]
    for row in samples:
        assert row.state == state_at(task, report, row.time)
    by_time = {r.time: dict(zip(traj.chain.links, traj.angles(r), strict=True)) for r in traj.rows}
    assert by_time[Fraction(1, 3)]["l1"] == (Fraction(1070, 3), 90)  # 350 + 20 t
    assert by_time[Fraction(1, 2)]["l1"][0] == 0  # the wrap: back-to-zero at 360
    assert by_time[Fraction(2, 3)]["l1"][0] == Fraction(10, 3)
    assert by_time[Fraction(4)]["l3"] == (45, 240)  # gravity: 200 + 10 t
    assert traj.rows[-1].time == 4 == traj.end_time


def test_rejected_plan_stops_at_the_failure(task):
    report, traj = run(task, INVALID, Fraction(1, 4))
    assert not report.valid
    last = traj.rows[-1]
    assert last.kind == "failure" and last.time == report.failure.time == 1
    assert last.state == report.failure.state
    assert all(r.time < 1 for r in traj.rows[:-1])
    assert "start-decrease" in traj.failure


def test_sample_times():
    assert sample_times(Fraction(1), Fraction(1, 2)) == [0, Fraction(1, 2), 1]
    assert sample_times(Fraction(9, 10), Fraction(1, 2)) == [0, Fraction(1, 2)]
    with pytest.raises(ValueError):
        sample_times(Fraction(1), Fraction(0))


def test_json_and_csv_hold_exact_and_float_values(task):
    _, traj = run(task, VALID, Fraction(1, 3))
    data = json.loads(to_json(traj))
    assert data["links"] == ["l3", "l2", "l1"] and data["valid"] and data["end_time"] == "4.000"
    first_sample = data["rows"][1]
    assert first_sample["time"] == "1/3" and first_sample["kind"] == "sample"
    assert first_sample["angles"]["l1"] == {
        "h": "1070/3",
        "v": "90",
        "h_float": 1070 / 3,
        "v_float": 90.0,
    }
    rows = list(csv.DictReader(io.StringIO(to_csv(traj))))
    assert len(rows) == len(traj.rows)
    assert rows[1]["l1.h"] == "1070/3" and float(rows[1]["l1.h_float"]) == pytest.approx(1070 / 3)
    assert rows[2]["events"].startswith("(back-to-zero l1 h)")


def test_cli_trajectory(tmp_path, capsys):
    out = tmp_path / "t.csv"
    code = main(
        [
            "trajectory",
            DOMAIN,
            PROBLEM,
            VALID,
            "--step",
            "0.5",
            "--format",
            "csv",
            "--out",
            str(out),
        ]
    )
    assert code == ExitCode.OK
    assert out.read_text().splitlines()[0].startswith("time,time_float,kind,happening")
    assert len(out.read_text().splitlines()) == 1 + 9  # 0, 0.5, ..., 4 (happenings merged)
    assert main(["trajectory", DOMAIN, PROBLEM, INVALID]) == ExitCode.PLAN_INVALID
    captured = capsys.readouterr()
    assert json.loads(captured.out)["rows"][-1]["kind"] == "failure"
    assert "drawn up to the failure" in captured.err or "INVALID" in captured.err
    assert main(["trajectory", DOMAIN, PROBLEM, VALID, "--step", "-1"]) == ExitCode.USAGE
    for absurd in ("1e999999999", "1/0", "1_0"):  # refused before any number is built
        assert main(["trajectory", DOMAIN, PROBLEM, VALID, "--step", absurd]) == ExitCode.USAGE


def test_a_step_that_asks_for_too_many_samples_is_refused(capsys):
    assert main(["trajectory", DOMAIN, PROBLEM, VALID, "--step", "1e-9"]) == ExitCode.USAGE
    assert "at most 100000" in capsys.readouterr().err
