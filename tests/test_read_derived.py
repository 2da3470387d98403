"""Derived predicates: read, expanded by the grounder into their bodies (a derived
numeric condition, one derived predicate over another), and the inputs refused."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smtplan_amao.cli import main
from smtplan_amao.encoding_config import EncodingConfig
from smtplan_amao.pipeline import load_task
from smtplan_amao.plan import read_plan
from smtplan_amao.planner import plan_task
from smtplan_amao.validate import validate

from .conftest import FIXTURES

DER = FIXTURES / "derived"
ROOMS = (DER / "rooms-domain.pddl", DER / "rooms-problem.pddl")


@pytest.mark.parametrize(
    ("plan", "kind"),
    [
        ("rooms-valid", None),
        ("rooms-off-too-soon", "precondition"),  # (warm a) false at 18 degrees
        ("rooms-overheated", "goal"),
        ("rooms-one-room", "goal"),  # (all-warm) false: a is cold
    ],
)
def test_known_plans(plan: str, kind: str | None) -> None:
    report = validate(load_task(*ROOMS), read_plan(DER / f"{plan}.plan"))
    if kind is None:
        assert report.valid, report.describe()
    else:
        assert not report.valid and report.failure.kind == kind, report.describe()


def test_derived_atoms_become_their_bodies() -> None:
    task = load_task(*ROOMS)
    assert not any("warm" in atom for atom in task.atoms)  # expanded, never a state atom
    off = next(a for a in task.actions if a.name == "(heat-off a)")
    assert "(temp a)" in str(off.precondition)


def test_planner_plans_validate() -> None:
    task = load_task(*ROOMS)
    out = plan_task(task, EncodingConfig(), bounds=range(0, 8))
    assert out.status == "plan" and out.report is not None and out.report.valid


def _domain(tmp_path: Path, derived: str, extra: str = "") -> tuple[str, str]:
    domain = tmp_path / "d.pddl"
    domain.write_text(
        "(define (domain d) (:requirements :derived-predicates)\n"
        " (:predicates (p) (q) (r))\n"
        f" {derived}\n"
        f" (:action go :parameters () :precondition (q) :effect (and (p) {extra})))\n"
    )
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem x) (:domain d) (:init (p)) (:goal (q)))")
    return str(domain), str(problem)


@pytest.mark.parametrize(
    ("derived", "extra", "code", "message"),
    [
        ("(:derived (q) (r)) (:derived (r) (q))", "", 34, "recursive derived predicates"),
        ("(:derived (q) (p))", "(q)", 30, "'q' is changed by an effect"),
        ("(:derived (q) (p)) (:derived (q) (r))", "", 30, "a second rule"),
        ("(:derived (q ?x) (p))", "", 30, "arity differs"),
        ("(:derived (q))", "", 30, "expected (:derived (p ?x - type) condition)"),
    ],
)
def test_bad_derived_predicates(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    derived: str,
    extra: str,
    code: int,
    message: str,
) -> None:
    domain, problem = _domain(tmp_path, derived, extra)
    assert main(["plan", domain, problem]) == code
    err = capsys.readouterr().err
    assert message in err and f"{domain}:3:" in err and "Traceback" not in err


@pytest.mark.parametrize("init", ["(p) (q)", "(p) (at 5 (q))"])  # a fact, a timed literal
def test_a_derived_fact_in_init_is_an_input_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], init: str
) -> None:
    domain, problem = _domain(tmp_path, "(:derived (q) (p))")
    Path(problem).write_text(f"(define (problem x) (:domain d) (:init {init}) (:goal (q)))")
    assert main(["plan", domain, problem]) == 30
    assert "derived predicate 'q' in :init" in capsys.readouterr().err


def test_a_goal_on_a_derived_predicate_plans(tmp_path: Path) -> None:
    domain, problem = _domain(tmp_path, "(:derived (q) (p))")
    out = plan_task(load_task(domain, problem), EncodingConfig(), bounds=range(0, 3))
    assert out.status == "plan" and out.bound == 0  # (p) holds at the start, so (q) does


BASIC = ["p0", "p1", "p2", "p3"]


def _formula(derived: int) -> st.SearchStrategy:
    leaves = [f"({p})" for p in BASIC] + [f"(d{j})" for j in range(derived)]
    return st.recursive(
        st.sampled_from(leaves),
        lambda inner: st.one_of(
            st.lists(inner, min_size=1, max_size=3).map(lambda xs: f"(and {' '.join(xs)})"),
            st.lists(inner, min_size=1, max_size=3).map(lambda xs: f"(or {' '.join(xs)})"),
            inner.map(lambda x: f"(not {x})"),
            st.tuples(inner, inner).map(lambda xy: f"(imply {xy[0]} {xy[1]})"),
        ),
        max_leaves=6,
    )


def _truth(text: str, true: set[str], rules: list[str]) -> bool:
    """Direct semantics: read the formula text and evaluate, derived atoms by their rule."""
    from smtplan_amao.sexp import SAtom, read_single

    def ev(node) -> bool:
        head, *args = node.items
        if isinstance(head, SAtom) and head.text in ("and", "or", "not", "imply"):
            vals = [ev(a) for a in args]
            return {"and": all(vals), "or": any(vals), "not": not vals[0],
                    "imply": (not vals[0]) or vals[-1]}[head.text]  # fmt: skip
        if head.text.startswith("d"):
            return ev(read_single(rules[int(head.text[1:])], "<rule>", "rule", [], []))
        return head.text in true

    return ev(read_single(text, "<goal>", "goal", [], []))


@settings(max_examples=40, deadline=None)
@given(
    rules=st.integers(0, 3).flatmap(
        lambda n: st.tuples(*[_formula(i) for i in range(n)]) if n else st.just(())
    ),
    goal_seed=st.data(),
    true=st.sets(st.sampled_from(BASIC)),
)
def test_expansion_agrees_with_the_rules(tmp_path_factory, rules, goal_seed, true) -> None:
    """Rules d_i over basic atoms and earlier d_j (so no recursion), a random goal over
    all of them, a random initial state: the grounded goal holds there exactly when the
    rules, evaluated directly, say it does."""
    goal = goal_seed.draw(_formula(len(rules)))
    tmp = tmp_path_factory.mktemp("derived")
    decls = " ".join(f"({p})" for p in BASIC + [f"d{i}" for i in range(len(rules))])
    rule_text = "\n".join(f" (:derived (d{i}) {body})" for i, body in enumerate(rules))
    (tmp / "d.pddl").write_text(
        f"(define (domain d) (:requirements :derived-predicates)\n (:predicates {decls})\n"
        f"{rule_text}\n (:action touch :parameters () :precondition (and)\n"
        f"  :effect (and {' '.join(f'({p})' for p in BASIC)})))\n"
    )
    init = " ".join(f"({p})" for p in sorted(true))
    (tmp / "p.pddl").write_text(f"(define (problem p) (:domain d) (:init {init}) (:goal {goal}))")
    from smtplan_amao.evaluate import holds, initial_state

    task = load_task(tmp / "d.pddl", tmp / "p.pddl")
    assert holds(task.goal, initial_state(task)) == _truth(goal, true, list(rules))
