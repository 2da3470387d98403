"""Parser, type checks and grounding on good and bad inputs, with exact messages."""

from fractions import Fraction

import pytest

from smtplan_amao import ir
from smtplan_amao.errors import ExitCode, InputError, UnsupportedFeature
from smtplan_amao.pipeline import load_task, task_sizes
from smtplan_amao.poly import Poly

from .conftest import FIXTURES

TANK_D = FIXTURES / "parser" / "tank-domain.pddl"
TANK_P = FIXTURES / "parser" / "tank-problem"


def test_tank_grounds_with_static_folding():
    warnings = []
    task = load_task(TANK_D, TANK_P, warnings)
    assert warnings == []
    # 'linked' is static: (open main) is dropped because (linked main main) is false
    assert sorted(a.name for a in task.actions) == [
        "(close a)",
        "(close b)",
        "(close main)",
        "(open a)",
        "(open b)",
    ]
    fill = next(p for p in task.processes if p.name == "(fill a)")
    assert fill.rates == (ir.RateTerm("(level a)", Poly.const(2)),)
    overflow = next(e for e in task.events if e.name == "(overflow a)")
    assert overflow.precondition == ir.And(
        (ir.Atom("(filling a)"), ir.Compare(">=", Poly.var("(level a)") - 10))
    )
    assert task.init_values["(level b)"] == Fraction(3, 2)
    assert task.metric is not None and task.metric.expr is None
    assert task_sizes(task)["flows"] == "constant"
    assert task.requirements == (":fluents", ":negative-preconditions", ":time", ":typing")


def test_names_are_case_insensitive(write):
    text = (
        TANK_D.read_text()
        .replace("(:action close", "(:ACTION Close")
        .replace("(filling ?t)))\n  (:process", "(FILLING ?T)))\n  (:process")
    )
    task = load_task(write("d.pddl", text), TANK_P)
    assert task.action("(close a)") is not None


DOMAIN = """(define (domain d)
  (:requirements :typing :fluents)
  (:types link plane)
  (:constants h - plane)
  (:predicates (p ?l - link) (q ?l - link ?x - plane))
  (:functions (angle ?l - link ?x - plane) (speed))
  {body})"""
PROBLEM = """(define (problem p) (:domain d)
  (:objects l1 l2 - link v - plane)
  (:init (p l1) (= (angle l1 v) 10) (= (speed) 1))
  (:goal {goal}))"""
GOOD_PROCESS = """(:process move :parameters (?l - link ?x - plane) :precondition (p ?l)
    :effect (increase (angle ?l ?x) (* #t (speed))))"""

BAD_DOMAINS = [
    (
        "(:action a :parameters (?l - link) :effect (p ?l)",
        "unbalanced parentheses",
        "7:53",
        "'(' opened at 1:1 is never closed: expected ')', found end of file",
    ),
    (
        "(:action a :parameters (?l - linc) :effect (p ?l))",
        "undeclared type 'linc'",
        "7:27",
        "expected a type declared in :types, found 'linc'",
    ),
    (
        "(:action a :parameters (?l - link) :effect (r ?l))",
        "expected an effect",
        "7:46",
        "in domain d > action a > effect",
    ),
    (
        "(:action a :parameters (?l - link) :precondition (r ?l) :effect (p ?l))",
        "undeclared predicate 'r'",
        "7:53",
        "in domain d > action a > precondition",
    ),
    (
        "(:action a :parameters (?l - link) :effect (p ?l ?l))",
        "wrong number of arguments for 'p'",
        "7:46",
        "expected 1 argument(s), found 2",
    ),
    (
        "(:action a :parameters (?x - plane) :effect (p ?x))",
        "type mismatch for argument ?l of 'p'",
        "7:50",
        "expected type link, found '?x' of type plane",
    ),
    (
        "(:action a :parameters (?l - link) :effect (p ?m))",
        "undeclared variable '?m'",
        "7:49",
        "found '?m'",
    ),
    (
        "(:action a :parameters (?l - link) :effect (increase (angle ?l h) (* #t (speed))))",
        "'#t' outside a continuous effect",
        "7:72",
        "in domain d > action a > effect",
    ),
    (
        "(:action a :parameters (?l - link) :effect (increase (size ?l) 1))",
        "undeclared function 'size'",
        "7:57",
        "expected a function declared in :functions, a number or (+ - * /), found 'size'",
    ),
    (
        "(:action a :parameters (?l - link) :effect (increase (p ?l) 1))",
        "expected a numeric expression",
        "7:57",
        "found 'p'",
    ),
    (
        "(:action a :parameters (?l - link) :effect (p ?l))\n"
        "  (:action a :parameters (?l - link) :effect (not (p ?l)))",
        "action 'a' is defined twice (first as action at 7:3)",
        "8:12",
        "expected one definition per operator name, found 'a'",
    ),
    (
        "(:action a :parameters (?l - link) :effect (p ?l))\n"
        "  (:durative-action a :parameters (?l - link) :duration (= ?duration 1)\n"
        "   :condition (at start (p ?l)) :effect (at end (not (p ?l))))",
        "durative action 'a' is defined twice (first as action at 7:3)",
        "8:21",
        "expected one definition per operator name, found 'a'",
    ),
    (
        "(:durative-action a :parameters (?l - link) :duration (= ?duration 1)\n"
        "   :condition (at start (p ?l)) :effect (at end (not (p ?l))))\n"
        "  (:durative-action a :parameters (?l - link) :duration (= ?duration 2)\n"
        "   :effect (at end (p ?l)))",
        "durative action 'a' is defined twice (first as durative action at 7:3)",
        "9:21",
        "expected one definition per operator name, found 'a'",
    ),
    (
        "(:action a :parameters (?l - link) :effects (p ?l))",
        "unknown keyword",
        "7:38",
        "expected :parameters or :precondition or :effect, found ':effects'",
    ),
    (
        "(:action a :parameters (?l - link) :precondition (= ?l nowhere) :effect (p ?l))",
        "undeclared constant 'nowhere'",
        "7:58",
        "expected a constant declared in :constants, an object or a parameter",
    ),
    (
        "(:action a :parameters (?l - link ?l - link) :effect (p ?l))",
        "variable '?l' declared twice",
        "7:37",
        "expected distinct variables, found '?l'",
    ),
    (
        "(:action a :parameters (?l - link) :effect (assign (angle ?l h) (^ (^ (speed) 32) 3)))",
        "unsupported PDDL+ feature: a polynomial of degree above 64",
        "7:67",
        "found '(^ ...)'",
    ),
    ("(:actions a)", "unknown domain section", "7:4", "found ':actions'"),
    (
        "(:process m :parameters (?l - link) :precondition (p ?l) "
        ":effect (increase (angle ?l h) (speed)))",
        "continuous effect without a '#t' factor",
        "7:91",
        "expected (* #t e), (* e #t) or #t",
    ),
    (
        "(:durative-action m :parameters (?l - link) :duration (= ?duration 1) :condition (p ?l))",
        "expected a timed condition",
        "7:84",
        "expected (at start c), (at end c) or (over all c)",
    ),
    (
        ") (:action a :parameters (?l - link) :effect (p ?l)))",
        "text after the end of the domain",
        "7:5",
        "expected end of file, found '(:action ...)'",
    ),
]


@pytest.mark.parametrize(("body", "message", "where", "detail"), BAD_DOMAINS)
def test_bad_domain_gives_one_clear_message(write, body, message, where, detail):
    domain = write("d.pddl", DOMAIN.format(body=body))
    problem = write("p.pddl", PROBLEM.format(goal="(p l1)"))
    with pytest.raises(InputError) as info:
        load_task(domain, problem)
    text = str(info.value)
    assert text.startswith(f"{domain}:{where}: error: {message}"), text
    assert detail in text
    expected_code = ExitCode.UNSUPPORTED if "unsupported" in message else ExitCode.INPUT_ERROR
    assert info.value.exit_code == expected_code


BAD_PROBLEMS = [
    ("(p l3)", "undeclared object or constant 'l3'", "4:13"),
    ("(p v)", "type mismatch for argument ?l of 'p'", "4:13"),
    ("(> (angle l1) 3)", "wrong number of arguments for 'angle'", "4:13"),
    ("(and (p l1) (at 3 (p l1)))", "unsupported PDDL+ feature: timed conditions", "4:22"),
    ("(> (speed) 1e999999999)", "number out of range: exponent beyond 1000 (in problem", "4:21"),
]


@pytest.mark.parametrize(("goal", "message", "where"), BAD_PROBLEMS)
def test_bad_problem_gives_one_clear_message(write, goal, message, where):
    domain = write("d.pddl", DOMAIN.format(body=GOOD_PROCESS))
    problem = write("p.pddl", PROBLEM.format(goal=goal))
    with pytest.raises(InputError) as info:
        load_task(domain, problem)
    assert str(info.value).startswith(f"{problem}:{where}: error: {message}"), str(info.value)


def test_published_quirks_are_warnings_not_errors(write):
    domain = write(
        "d.pddl", DOMAIN.format(body=GOOD_PROCESS).replace("(:requirements :typing :fluents)", "")
    )
    problem = write(
        "p.pddl",
        """(define (problem p) (:domain d)
      (:objects l1 l2 - link v h - plane)
      (:init (p l1) (ghost l1) (= (weight l2) 4) (= (angle l1 v) 10) (= (speed) 1))
      (:goal (> (angle l1 v) 11)))""",
    )
    warnings = []
    task = load_task(domain, problem, warnings)
    messages = [w.message for w in warnings]
    assert any("no :requirements" in m for m in messages)
    assert any("object 'h' repeats a domain constant" in m for m in messages)
    assert any("undeclared predicate 'ghost' ignored" in m for m in messages)
    assert any("undeclared function 'weight' ignored" in m for m in messages)
    assert [p.name for p in task.processes if p.name.startswith("(move l1")] == [
        "(move l1 h)",
        "(move l1 v)",
    ]


def test_time_factor_in_either_order_and_decrease(write):
    body = """(:process m :parameters (?l - link) :precondition (p ?l)
      :effect (and (decrease (angle ?l h) (* #t 2 (speed))) (increase (angle ?l h) #t)))"""
    task = load_task(
        write("d.pddl", DOMAIN.format(body=body)), write("p.pddl", PROBLEM.format(goal="(p l1)"))
    )
    process = next(p for p in task.processes if p.name == "(m l1)")
    assert [r.rate for r in process.rates] == [Poly.const(-2), Poly.const(1)]


def test_forall_when_imply_and_equality_are_grounded(write):
    body = """(:action a :parameters (?l - link)
      :precondition (and (imply (p ?l) (exists (?m - link) (not (= ?m ?l)))))
      :effect (forall (?m - link) (when (p ?m) (q ?m h))))"""
    task = load_task(
        write("d.pddl", DOMAIN.format(body=body)), write("p.pddl", PROBLEM.format(goal="(q l1 h)"))
    )
    action = task.action("(a l1)")
    assert action.precondition == ir.TRUE  # p is static and exists holds
    assert action.effects == (ir.BoolEffect("(q l1 h)", True),)  # (p l2) is false


def test_division_by_a_fluent_is_a_reciprocal_guarded_by_a_non_zero_divisor(write):
    body = """(:action a :parameters (?l - link ?x - plane) :precondition (p ?l)
      :effect (assign (angle ?l ?x) (/ 1 (* 2 (angle ?l ?x)))))"""
    task = load_task(
        write("d.pddl", DOMAIN.format(body=body)), write("p.pddl", PROBLEM.format(goal="(p l1)"))
    )
    angle = Poly.var("(angle l1 v)")
    action = task.action("(a l1 v)")
    assert action.precondition == ir.Compare("!=", angle)  # (p l1) is static and true
    (effect,) = action.effects
    assert effect.expr == Poly.reciprocal(angle) * Fraction(1, 2)


def test_division_by_a_continuously_changed_fluent_is_named_with_its_position(write):
    """Refused where it is watched over an interval (an event's precondition); an
    action's precondition is evaluated at one instant and keeps it."""
    watched = """
    (:event ev :parameters (?l - link ?x - plane) :precondition (> (/ 1 (angle ?l ?x)) 2)
      :effect (q ?l h))"""
    instant = watched.replace("(:event ev", "(:action a")
    problem = write("p.pddl", PROBLEM.format(goal="(q l1 h)"))
    load_task(write("i.pddl", DOMAIN.format(body=GOOD_PROCESS + instant)), problem)
    domain = write("d.pddl", DOMAIN.format(body=GOOD_PROCESS + watched))
    with pytest.raises(UnsupportedFeature) as info:
        load_task(domain, problem)
    text = str(info.value)
    assert text.startswith(
        f"{domain}:9:68: error: unsupported PDDL+ feature: division by a fluent that changes"
    ), text
    assert "(angle l1 h) changed by a continuous effect" in text
    assert info.value.exit_code == ExitCode.UNSUPPORTED


def test_trailing_close_paren_is_a_warning(write):
    domain = write("d.pddl", DOMAIN.format(body=GOOD_PROCESS) + " )")
    warnings = []
    load_task(domain, write("p.pddl", PROBLEM.format(goal="(p l1)")), warnings)
    lines = domain.read_text().splitlines()
    where = f"{len(lines)}:{len(lines[-1])}"
    assert f"{domain}:{where}: warning: ')' too many after the end of the domain ignored" in [
        str(w) for w in warnings
    ]


WIDER = """(define (domain w) (:requirements :typing)
  (:types thing - object box ball - thing)
  (:predicates (on ?x - thing) (hot ?b - box))
  (:action heat :parameters (?x - thing) :precondition (on ?x) :effect (hot ?x)))"""
WIDER_PROBLEM = """(define (problem w1) (:domain w) (:objects b - box c - ball)
  (:init (on b)) (:goal (hot b)))"""


def test_a_wider_argument_type_that_overlaps_is_a_warning(write):
    """``?x - thing`` given to ``(hot ?b - box)``: boxes fit, so it is read with a warning;
    disjoint types (``plane`` for ``link``) stay an error (BAD_DOMAINS)."""
    warnings = []
    task = load_task(write("d.pddl", WIDER), write("p.pddl", WIDER_PROBLEM), warnings)
    assert any("declared box; '?x' has the wider type thing" in w.message for w in warnings)
    assert "(heat b)" in [a.name for a in task.actions]


MATH = """(define (domain m) (:requirements :fluents :time)
  (:predicates (on)) (:functions (x) (cap))
  (:action go :parameters () :precondition (and (not (on)) (< (x) {bound})) :effect (on))
  (:process fill :parameters () :precondition (on) :effect (increase (x) (* #t 1))))"""
MATH_PROBLEM = """(define (problem m1) (:domain m) (:init (= (x) 0) (= (cap) 7))
  (:goal (>= (x) {goal})))"""


@pytest.mark.parametrize(
    ("goal", "value"),
    [("(abs (- 3 5))", 2), ("(max (cap) 10 4)", 10), ("(min (cap) 10)", 7), ("(sqrt 2.25)", 1.5)],
)
def test_dialect_functions_of_constants_are_folded(write, goal: str, value: float) -> None:
    domain = write("d.pddl", MATH.format(bound="1"))
    task = load_task(domain, write("p.pddl", MATH_PROBLEM.format(goal=goal)))
    assert task.goal == ir.Compare(">=", Poly.var("(x)") - Poly.const(Fraction(value)))


@pytest.mark.parametrize(
    ("bound", "goal", "message"),
    [
        ("(abs (x))", "1", "the function 'abs' of a value that can change"),
        ("1", "(sqrt 2)", "the function 'sqrt' with an irrational or undefined value"),
    ],
)
def test_dialect_functions_of_changing_values_are_unsupported(write, bound, goal, message):
    domain = write("d.pddl", MATH.format(bound=bound))
    problem = write("p.pddl", MATH_PROBLEM.format(goal=goal))
    with pytest.raises(UnsupportedFeature, match=message) as info:
        load_task(domain, problem)
    assert info.value.position is not None


def test_a_dialect_function_with_the_wrong_arity_is_an_input_error(write):
    domain = write("d.pddl", MATH.format(bound="(min (cap))"))
    with pytest.raises(InputError, match="wrong number of operands for 'min'"):
        load_task(domain, write("p.pddl", MATH_PROBLEM.format(goal="1")))
