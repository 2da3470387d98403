"""Constructs of published PDDL+ benchmarks, on small fixtures written for this project.

Each fixture under ``tests/fixtures/published-style/`` shows, in our own words, one
construct that a published set uses and that the front end once rejected, misread or
crashed on (found by running the published sets; see each test's docstring).
"""

from __future__ import annotations

from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.validate import validate

from .conftest import FIXTURES

STYLE = FIXTURES / "published-style"


def load(domain: str, problem: str | None = None, warnings: list | None = None):
    return load_task(
        STYLE / f"{domain}-domain.pddl", STYLE / f"{problem or domain}-problem.pddl", warnings
    )


def test_events_on_a_fluent_that_never_has_a_value_are_dropped():
    """AMAO paper files give no angle to the anchor link; its wraparound events read
    an undefined value (comparison false), so they can never fire. Before, the encoder
    planned with them and the validator rejected the plan (internal error, exit 35)."""
    task = load("hinge")
    assert {e.name for e in task.events} == {
        "(wrap-high mid)",
        "(wrap-high tip)",
        "(wrap-low mid)",
        "(wrap-low tip)",
    }
    report = validate(task, read_plan(STYLE / "hinge.plan"))
    assert report.valid, report.describe()
    assert [h.events for h in report.happenings if h.events] == [["(wrap-high mid)"]]
