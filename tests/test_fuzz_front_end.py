"""Random mutations of real domain text: always a message and an exit code, never a crash."""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smtplan_amao.errors import SmtplanError
from smtplan_amao.pipeline import load_task

from .conftest import FIXTURES

DOMAIN = (FIXTURES / "parser" / "tank-domain.pddl").read_text()
PROBLEM = (FIXTURES / "parser" / "tank-problem").read_text()
PIECES = [
    "(",
    ")",
    "?t",
    "#t",
    "-",
    " - ",
    "(and",
    "(not",
    ":effect",
    ":parameters",
    "1.5",
    "(increase",
    "(* #t 2)",
    "(level ?t)",
    "tank",
    "(>=",
    ";",
    "\n",
    "x",
    "(either a b)",
]


@st.composite
def mutated(draw, text: str) -> str:
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        kind = draw(st.sampled_from(["delete", "insert", "truncate", "duplicate"]))
        if kind == "delete":
            j = draw(st.integers(i, min(len(text), i + 12)))
            text = text[:i] + text[j:]
        elif kind == "insert":
            text = text[:i] + draw(st.sampled_from(PIECES)) + text[i:]
        elif kind == "truncate":
            text = text[:i]
        else:
            j = draw(st.integers(i, min(len(text), i + 30)))
            text = text[:j] + text[i:j] + text[j:]
    return text


def _load(tmp_path, domain: str, problem: str) -> None:
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(domain)
    p.write_text(problem)
    try:
        load_task(d, p)
    except SmtplanError as exc:
        message = str(exc)
        assert message and "error" in message
        assert exc.exit_code in (30, 34)


@settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(text=mutated(DOMAIN))
def test_mutated_domain_never_crashes(tmp_path, text):
    _load(tmp_path, text, PROBLEM)


@settings(
    max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(text=mutated(PROBLEM))
def test_mutated_problem_never_crashes(tmp_path, text):
    _load(tmp_path, DOMAIN, text)


@settings(max_examples=200, deadline=None)
@given(text=st.text(alphabet="() ;\n?#-:abt0123456789.", max_size=80))
def test_random_text_never_crashes(tmp_path_factory, text):
    _load(tmp_path_factory.mktemp("r"), text, PROBLEM)
