"""Which times of an optimised plan are kept as they are (the rest are tidied)."""

from fractions import Fraction as F

import pytest

from smtplan_amao.plan_optimize import _short


@pytest.mark.parametrize(
    ("time", "kept"),
    [
        (F(10, 3), True),  # an exact rational optimum
        (F(1347, 125), True),  # a decimal
        (F(7, 8), True),  # a power of two that a decimal has
        (F(88269, 8192), False),  # a nonlinear model's sample point
        (F(5, 2**38), False),
        (F(1, 3 * 10**5), False),  # a long denominator
    ],
)
def test_a_model_s_dyadic_time_is_not_kept_but_a_small_fraction_is(time: F, kept: bool) -> None:
    assert _short(time) is kept
