"""The command line: exit codes and messages, never a traceback."""

import subprocess
import sys

from smtplan_amao.cli import main
from smtplan_amao.errors import ExitCode

from .conftest import FIXTURES

TANK_D = str(FIXTURES / "parser" / "tank-domain.pddl")
TANK_P = str(FIXTURES / "parser" / "tank-problem")


def test_parse_prints_sizes(capsys):
    assert main(["parse", TANK_D, TANK_P]) == ExitCode.OK
    out = capsys.readouterr().out
    assert "actions: 5" in out and "processes: 3" in out and "flows: constant" in out


def test_missing_file_is_an_input_error(capsys):
    assert main(["parse", TANK_D, "/nonexistent/problem.pddl"]) == ExitCode.INPUT_ERROR
    err = capsys.readouterr().err
    assert "file not found" in err and "Traceback" not in err


def test_syntax_error_exit_code_and_message(tmp_path, capsys):
    bad = tmp_path / "d.pddl"
    bad.write_text("(define (domain d)\n  (:predicates (p))\n  (:action a :effect (p))")
    assert main(["parse", str(bad), TANK_P]) == ExitCode.INPUT_ERROR
    err = capsys.readouterr().err
    assert err.startswith(f"{bad}:3:26: error: unbalanced parentheses")


def test_unsupported_feature_exit_code(tmp_path, capsys):
    bad = tmp_path / "d.pddl"
    bad.write_text("(define (domain d) (:durative-action a :parameters ()))")
    assert main(["parse", str(bad), TANK_P]) == ExitCode.UNSUPPORTED
    assert "unsupported PDDL+ feature: :durative-action" in capsys.readouterr().err


def test_usage_error_exit_code(capsys):
    assert main(["no-such-command"]) == ExitCode.USAGE


def test_console_script_runs_without_traceback(tmp_path):
    bad = tmp_path / "d.pddl"
    bad.write_text("(define (domain d) (:types a - ) )")
    run = subprocess.run(
        [sys.executable, "-m", "smtplan_amao.cli", "parse", str(bad), TANK_P],
        capture_output=True,
        text=True,
    )
    assert run.returncode == ExitCode.INPUT_ERROR
    assert "Traceback" not in run.stderr and "missing type after '-'" in run.stderr
