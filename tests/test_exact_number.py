"""Numbers of PDDL and plan files read exactly, without building absurd ones."""

from fractions import Fraction

import pytest

from smtplan_amao.exact_number import MAX_EXPONENT, NumberOutOfRange, exact_number


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("12.5", Fraction(25, 2)),
        ("-0.1", Fraction(-1, 10)),
        ("3/2", Fraction(3, 2)),
        ("1e3", Fraction(1000)),
        (f"2e-{MAX_EXPONENT}", Fraction(2, 10**MAX_EXPONENT)),
        (".5", Fraction(1, 2)),
    ],
)
def test_numbers_are_exact(text: str, value: Fraction) -> None:
    assert exact_number(text) == value


@pytest.mark.parametrize("text", ["1/0", "0/0", "1_0", "x1", "e5", "1e", "--1", ""])
def test_what_is_no_number(text: str) -> None:
    assert exact_number(text) is None


@pytest.mark.parametrize("text", ["1e999999999", "1e-99999999", f"5E+{MAX_EXPONENT + 1}"])
def test_absurd_exponents_are_refused_before_they_are_built(text: str) -> None:
    with pytest.raises(NumberOutOfRange):
        exact_number(text)


def test_a_name_that_ends_like_an_exponent_is_no_number() -> None:
    assert exact_number("speed-e99999") is None
