"""3D pictures, headless: sizes, frame counts, geometry against the trajectory, failures."""

from fractions import Fraction

import pytest

from smtplan_amao.cli import main
from smtplan_amao.errors import ExitCode
from smtplan_amao.kinematics import discover_chain, end_points
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.scene import Frame, Grip, goal_marks, grips, thin
from smtplan_amao.trajectory import angle_floats, build
from smtplan_amao.validate import validate

from .conftest import FIXTURES

SHOW = FIXTURES / "show"
DOMAIN, PROBLEM = str(SHOW / "amao3-domain.pddl"), str(SHOW / "amao3-problem.pddl")
VALID, INVALID = str(SHOW / "amao3-valid.plan"), str(SHOW / "amao3-invalid.plan")


@pytest.fixture(scope="module")
def task():
    return load_task(DOMAIN, PROBLEM)


@pytest.fixture(scope="module")
def chain(task):
    return discover_chain(task)


def report_of(task, plan):
    return validate(task, read_plan(plan))


def test_goal_marks_read_from_the_goal(task, chain):
    marks = {(m.link, m.plane, m.op, m.value) for m in goal_marks(task, chain)}
    assert marks == {("l1", "h", "<", 30), ("l1", "h", ">", 0), ("l3", "v", ">", 230)}


def test_grippers_from_the_state(task, chain):
    report = report_of(task, VALID)
    during, after = report.happenings[1].state, report.happenings[2].state
    assert grips(task, chain, during) == (Grip("l1", "turns h +"), Grip("l2", "kept still"))
    assert grips(task, chain, after) == ()


def _frame(time, kind):
    return Frame(Fraction(time), kind, "", (), (), (), ())


def test_thin_keeps_ends_and_happenings_first():
    samples = [_frame(t, "sample") for t in range(10)]
    assert [f.time for f in thin(samples, 4)] == [0, 3, 6, 9]
    assert thin(samples[:3], 4) == samples[:3]
    mixed = samples[:]
    mixed[4] = _frame(4, "happening")  # a wrap between samples survives thinning
    assert [f.time for f in thin(mixed, 3)] == [0, 4, 9]
    assert [f.time for f in thin(mixed, 5)] == [0, 3, 4, 6, 9]


def _frames(task, chain, plan, **kw):
    pytest.importorskip("matplotlib", reason="the viz extra draws the pictures")
    from smtplan_amao import draw

    return draw, *draw.still_frames(task, chain, report_of(task, plan) if plan else None, **kw)


def test_still_frames_are_initial_every_happening_and_final(task, chain):
    _, frames, _ = _frames(task, chain, VALID)
    assert [f.kind for f in frames] == ["initial", "happening", "happening", "happening", "final"]
    assert [f.time for f in frames] == [0, 0, Fraction(1, 2), 1, 4]
    assert frames[1].grips and not frames[-1].grips
    assert frames[-1].goals_met == (True, None, True)  # l3, l2, l1: goals hold at the end


def test_drawn_end_points_match_trajectory_angles(task, chain):
    _, frames, _ = _frames(task, chain, VALID, length=1.5)
    report = report_of(task, VALID)
    traj = build(task, report, chain)
    for frame, row in zip(frames[1:], traj.rows, strict=True):
        assert frame.angles == tuple(angle_floats(traj, row))
        assert frame.points == tuple(end_points(traj.angles(row), 1.5))
    tip = frames[-1].points[-1]  # l3 (45, 240), l2 (0, 90), l1 (10, 60) by hand
    assert tip[2] == pytest.approx(1.5 * (0.5 + 0 - 0.5))


def test_rejected_plan_drawn_up_to_the_failure(task, chain, tmp_path):
    draw, frames, marks = _frames(task, chain, INVALID)
    assert [f.kind for f in frames][-1] == "failure"
    assert frames[-1].time == 1 and all(f.time <= 1 for f in frames)
    assert "start-decrease" in frames[-1].failure and "FAILURE" in frames[-1].caption
    assert not any(f.failure for f in frames[:-1])
    size = draw.write_still(frames, marks, chain, tmp_path / "bad.png", 1.0)
    from PIL import Image

    assert Image.open(tmp_path / "bad.png").size == size == (4 * 256, 256)


def test_png_grid_size(task, chain, tmp_path):
    draw, frames, marks = _frames(task, chain, VALID)
    out = tmp_path / "ok.png"
    draw.write_still(frames, marks, chain, out, 1.0)
    from PIL import Image

    assert Image.open(out).size == (4 * 256, 2 * 256)  # 5 frames, 4 columns


def test_gif_frame_count_and_size(task, chain, tmp_path):
    draw, _, _ = _frames(task, chain, None)
    report = report_of(task, VALID)
    frames, marks = draw.gif_frames(task, chain, report, Fraction(1))
    assert [f.time for f in frames] == [0, Fraction(1, 2), 1, 2, 3, 4]  # steps + the wrap
    traj = build(task, report, chain, Fraction(1))
    for frame, row in zip(frames, traj.rows, strict=True):
        assert frame.points == tuple(end_points(traj.angles(row), 1.0))
    out = tmp_path / "plan.gif"
    assert draw.write_gif(frames, marks, chain, out, 1.0) == 6
    from PIL import Image

    image = Image.open(out)
    assert image.size == (400, 400) and image.n_frames == 6


def test_cli_show(tmp_path, capsys):
    pytest.importorskip("matplotlib", reason="the viz extra draws the pictures")
    from PIL import Image

    out = tmp_path / "init.png"
    assert main(["show", DOMAIN, PROBLEM, "--out", str(out)]) == ExitCode.OK
    assert Image.open(out).size == (256, 256)
    gif = tmp_path / "bad.gif"
    args = ["show", DOMAIN, PROBLEM, INVALID, "--out", str(gif), "--step", "1/2"]
    assert main(args) == ExitCode.PLAN_INVALID
    assert Image.open(gif).n_frames == 3  # 0, 0.5 (the wrap), 1 (the failure)
    assert "drawn up to the failure" in capsys.readouterr().err
    assert main(["show", DOMAIN, PROBLEM, "--out", str(tmp_path / "x.svg")]) == ExitCode.USAGE


def test_missing_matplotlib_is_exit_34(monkeypatch, tmp_path, capsys):
    import builtins

    real_import = builtins.__import__

    def no_mpl(name, *args, **kwargs):
        if name.startswith("matplotlib"):
            raise ImportError(name=name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_mpl)
    assert main(["show", DOMAIN, PROBLEM, "--out", str(tmp_path / "a.png")]) == ExitCode.UNSUPPORTED
    assert "viz extra" in capsys.readouterr().err
