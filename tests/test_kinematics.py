"""Forward kinematics on hand-computed configurations, and chain discovery."""

import math
from fractions import Fraction

import pytest
import sympy

from smtplan_amao import ir
from smtplan_amao.errors import InputError
from smtplan_amao.kinematics import (
    Chain,
    chain_order,
    direction,
    discover_chain,
    end_points,
    identify_planes,
    split_atom,
)
from smtplan_amao.pipeline import load_task

from .conftest import FIXTURES

SHOW = FIXTURES / "show"
R2 = math.sqrt(2) / 2
R3 = math.sqrt(3)


def close(a, b, tol=1e-12):
    return all(abs(x - y) <= tol for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize(
    "theta, gamma, expected",
    [
        (0, 0, (0, 0, -1)),  # rest under gravity: straight down
        (123, 0, (0, 0, -1)),  # azimuth does not matter straight down
        (0, 90, (1, 0, 0)),
        (90, 90, (0, 1, 0)),
        (180, 90, (-1, 0, 0)),
        (0, 180, (0, 0, 1)),  # 180 on the vertical plane: up along z
        (0, 270, (-1, 0, 0)),  # past the top, on the other side
        (0, 360, (0, 0, -1)),  # 360 is 0
        (-90, 90, (0, -1, 0)),  # below 0 (before a back-to-360 event) wraps too
        (45, 90, (R2, R2, 0)),
        (30, 60, (0.75, R3 / 4, -0.5)),
        (Fraction(45), Fraction(135), (0.5, 0.5, R2)),
    ],
)
def test_direction_hand_computed(theta, gamma, expected):
    assert close(direction(theta, gamma), expected)


def test_direction_exact_at_right_angles():
    assert direction(Fraction(90), Fraction(90)) == (0.0, 1.0, 0.0)
    assert direction(Fraction(450), Fraction(-180)) == (0.0, 0.0, 1.0)


def test_direction_of_irrational_angle():
    d = direction(sympy.sqrt(2) * 30, Fraction(90))
    angle = math.radians(math.sqrt(2) * 30)
    assert close(d, (math.cos(angle), math.sin(angle), 0.0))


def test_end_points_chain_of_three():
    pts = end_points([(0, 90), (90, 90), (0, 180)], length=2.0)
    assert close([c for p in pts for c in p], [0, 0, 0, 2, 0, 0, 2, 2, 0, 2, 2, 2])


def test_end_points_hanging_chain_and_unit_links():
    pts = end_points([(10, 0), (200, 360), (45, 90)])
    assert close(pts[2], (0, 0, -2)) and close(pts[3], (R2, R2, -2))
    assert all(math.isclose(math.dist(a, b), 1.0) for a, b in zip(pts, pts[1:], strict=False))


def test_split_atom():
    assert split_atom("(angle l1 h)") == ("angle", ("l1", "h"))
    assert split_atom("(in-use)") == ("in-use", ())


def test_identify_planes_by_name_and_option():
    assert identify_planes(["h", "v"]) == ("h", "v")
    assert identify_planes(["xaxes", "zaxes"]) == ("xaxes", "zaxes")
    assert identify_planes(["p", "zaxes"]) == ("p", "zaxes")
    assert identify_planes(["a", "b"], vertical="a") == ("b", "a")
    with pytest.raises(InputError, match="cannot tell"):
        identify_planes(["a", "b"])
    with pytest.raises(InputError, match="no plane"):
        identify_planes(["h", "v"], horizontal="q")
    with pytest.raises(InputError, match="two angle planes"):
        identify_planes(["h"])


def test_discover_chain_from_fixture():
    task = load_task(SHOW / "amao3-domain.pddl", SHOW / "amao3-problem.pddl")
    chain = discover_chain(task)
    assert chain == Chain(("l3", "l2", "l1"), "h", "v")  # l3 affects the others: the base
    assert chain.angles(task.init_values)[0] == (45, 200)


def _task(static: set[str]) -> ir.Task:
    return ir.Task(
        "d", "p", (), (), (), frozenset(), {}, (), (), (), ir.TRUE, None, frozenset(static)
    )


def test_chain_order_without_facts_is_name_order():
    assert chain_order(_task(set()), ["l1", "l2", "l10"]) == ("l1", "l2", "l10")


def test_chain_order_follows_connected_from_the_affecting_end():
    facts = {"(connected a b)", "(connected b c)", "(affects c b)", "(affects c a)"}
    assert chain_order(_task(facts), ["a", "b", "c"]) == ("c", "b", "a")
    assert chain_order(_task(facts - {"(affects c b)", "(affects c a)"}), ["a", "b", "c"]) == (
        "a",
        "b",
        "c",
    )
