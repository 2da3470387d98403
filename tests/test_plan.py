"""Plan readers (VAL style, ENHSP, JSON) and writers, with exact times and positions."""

import json
from fractions import Fraction

import pytest

from smtplan_amao.errors import InputError
from smtplan_amao.plan import (
    Plan,
    PlanStep,
    format_time,
    parse_plan,
    plan_to_json,
    read_plan,
    write_val,
)

F = Fraction


def test_val_style_with_exact_times_and_durations():
    plan = parse_plan("0.000: (Start-Increase L1  L2 v) [0.000]\n3/2: (stop l1 l2 v) [0]\n")
    assert [(s.time, s.action, s.duration, s.line) for s in plan.steps] == [
        (F(0), "(Start-Increase L1 L2 v)", F(0), 1),  # spelling kept: the task folds it
        (F(3, 2), "(stop l1 l2 v)", F(0), 2),
    ]
    assert plan.end() == F(3, 2) and plan.end_time is None


def test_decimal_times_are_exact():
    plan = parse_plan("1.25: (a)\n0.1: (b)\n")
    assert [s.time for s in plan.steps] == [F(1, 10), F(5, 4)]


def test_end_line_comment_and_planend():
    assert parse_plan("0: (a)\n; end 12.5\n").end() == F(25, 2)
    assert parse_plan("0: (a)\n12.5: @PlanEND\n").end() == F(25, 2)


def test_same_time_keeps_file_order():
    plan = parse_plan("2: (b)\n1: (c)\n2: (a)\n")
    groups = [(t, [s.action for s in steps]) for t, steps in plan.happenings()]
    assert groups == [(F(1), ["(c)"]), (F(2), ["(b)", "(a)"])]


def test_comments_and_blank_lines_ignored():
    plan = parse_plan("; a plan\n\n0: (a) ; trailing\n")
    assert [s.action for s in plan.steps] == ["(a)"]


def test_enhsp_format_with_waiting_and_planend():
    text = (
        "0.0: (start l1)\n0.0: -----waiting---- [2.5]\n"
        "2.5: (stop l1)\n2.5: -----waiting---- [3.5]\n"
    )
    plan = parse_plan(text)
    assert [(s.time, s.action) for s in plan.steps] == [
        (F(0), "(start l1)"),
        (F(5, 2), "(stop l1)"),
    ]
    assert plan.end() == F(7, 2)
    assert parse_plan("0.0: (a)\n4.0: @PlanEND\n").end() == 4


def test_enhsp_log_only_plan_part_is_read():
    log = "Domain parsed\nFound Plan:\n0.0: (a)\n1.0: (b)\n\nPlan-Length:2\nElapsed Time: 1.0\n"
    plan = parse_plan(log)
    assert [s.action for s in plan.steps] == ["(a)", "(b)"]


def bad(text: str) -> InputError:
    with pytest.raises(InputError) as info:
        parse_plan(text, "p.plan")
    return info.value


def test_bad_time_message_and_position():
    err = bad("0: (a)\n  x1: (b)\n")
    assert (err.position.line, err.position.col) == (2, 3)
    assert str(err).startswith("p.plan:2:3: error: bad time (in plan)")
    assert "found 'x1'" in str(err)


@pytest.mark.parametrize(
    ("text", "message", "col"),
    [
        ("0: (a)\n1/0: (b)\n", "bad time", 1),  # no value
        ("0: (a)\n  0/0: (b)\n", "bad time", 3),
        ("0: (a) [1/0]\n", "bad time", 7),
        ("0: (a)\n; end 1e999999999\n", "time out of range: exponent beyond 1000", 7),
    ],
)
def test_times_without_a_usable_value(text: str, message: str, col: int):
    err = bad(text)
    assert err.message == message and err.position.col == col, str(err)


def test_negative_time_rejected():
    err = bad("-1: (a)\n")
    assert err.message == "bad time" and err.position.line == 1


def test_missing_action_parenthesis():
    err = bad("0: (a)\n1:   a b\n")
    assert err.message == "expected an action" and (err.position.line, err.position.col) == (2, 6)
    assert "found 'a b'" in str(err)


def test_unclosed_action():
    err = bad("0: (a b\n")
    assert err.message == "expected an action" and err.position.col == 4


def test_bad_duration():
    err = bad("0: (a) [x]\n")
    assert err.message == "bad time" and err.position.line == 1
    err = bad("0: (a) 3\n")
    assert err.message == "expected a duration" and err.position.col == 7


def test_not_a_plan_line():
    err = bad("hello world\n")
    assert err.message == "expected a plan step" and (err.position.line, err.position.col) == (1, 1)


def test_end_before_last_step():
    err = bad("0: (a)\n5: (b)\n; end 3\n")
    assert err.message == "plan end time is before the last step" and err.position.line == 2


def test_read_missing_file(tmp_path):
    with pytest.raises(InputError, match="cannot read plan file"):
        read_plan(tmp_path / "nope.plan")


def test_format_time_exact():
    assert format_time(F(0)) == "0.000"
    assert format_time(F(5, 4)) == "1.250"
    assert format_time(F(1, 10000)) == "0.0001"
    assert format_time(F(1, 3)) == "1/3"
    assert format_time(F(25, 2)) == "12.500"


def test_val_writer_round_trips_exactly(write):
    plan = Plan([PlanStep(F(1, 3), "(a x)"), PlanStep(F(7, 8), "(b)")], end_time=F(2, 7))
    plan.end_time = F(9, 7)
    text = write_val(plan)
    assert text == "1/3: (a x) [0.000]\n0.875: (b) [0.000]\n; end 9/7\n"
    again = read_plan(write("p.plan", text))
    assert [(s.time, s.action) for s in again.steps] == [(F(1, 3), "(a x)"), (F(7, 8), "(b)")]
    assert again.end() == F(9, 7)


def test_json_writer_and_reader_round_trip():
    plan = Plan([PlanStep(F(0), "(a)"), PlanStep(F(0), "(b)"), PlanStep(F(1, 3), "(c)")], F(2))
    data = plan_to_json(plan, "valid", events=[(F(1, 2), ["(ev)"])])
    assert data["status"] == "valid" and data["end_time"] == "2.000"
    assert [(h["time"], h["actions"], h["events"]) for h in data["happenings"]] == [
        ("0.000", ["(a)", "(b)"], []),
        ("1/3", ["(c)"], []),
        ("0.500", [], ["(ev)"]),
    ]
    assert data["happenings"][2]["time_float"] == 0.5
    again = parse_plan(json.dumps(data))
    assert [(s.time, s.action) for s in again.steps] == [(s.time, s.action) for s in plan.steps]
    assert again.end() == 2


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ('{"happenings": [{"time": "x"}]}', "non-negative number"),
        ('{"happenings": [{"time": 0, "actions": [null]}]}', "must be a string"),
        ('{"happenings": [{"time": 0, "actions": [123]}]}', "must be a string"),
        ('{"happenings": [{"time": Infinity, "actions": ["(a)"]}]}', "Infinity"),
        ('{"happenings": [{"time": 0, "actions": ["(a)"]}], "end_time": 1e400}', "Infinity"),
        ('{"happenings": [{"time": -1, "actions": ["(a)"]}]}', "non-negative number"),
        ('{"happenings": [{"time": [1], "actions": ["(a)"]}]}', "number or its text"),
    ],
)
def test_bad_json_plan(text: str, why: str):
    with pytest.raises(InputError, match="bad JSON plan") as info:
        parse_plan(text, "p.json")
    assert why in str(info.value)


def test_enhsp_steps_after_the_last_wait_extend_the_end():
    text = "0.0: (start l1)\n0.0: -----waiting---- [2.5]\n2.5: (stop l1)\n"
    assert parse_plan(text).end() == F(5, 2)
    assert parse_plan("0.0: -----waiting---- [1.0]\n3.0: (a)\n").end() == 3


def test_a_json_plan_ending_before_its_last_step_is_placed_at_its_first_line():
    err = bad('{"happenings": [{"time": "5", "actions": ["(b)"]}], "end_time": "3"}')
    assert err.message == "plan end time is before the last step"
    assert (err.position.line, err.position.col) == (1, 1)
