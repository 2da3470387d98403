"""Numbers as written in PDDL and plan files, read exactly.

``Fraction`` reads ``1e999999999`` by building a number of a billion digits, which no
planning task needs and which takes minutes: exponents beyond ``MAX_EXPONENT`` are
refused, as is a zero denominator (``1/0``)."""

from __future__ import annotations

import re
from fractions import Fraction

MAX_EXPONENT = 1000
_EXPONENT = re.compile(r"[eE]([+-]?\d+)$")


class NumberOutOfRange(ValueError):
    """A number whose decimal exponent is beyond ``MAX_EXPONENT``."""


def exact_number(text: str) -> Fraction | None:
    """``text`` as a Fraction, None when it is not a number (or divides by zero);
    NumberOutOfRange when its exponent is too large to be meant. Python's digit
    separators (``1_0``) are no PDDL."""
    if "_" in text:
        return None
    exponent = _EXPONENT.search(text)
    if exponent is not None and abs(int(exponent.group(1))) > MAX_EXPONENT:
        if _is_decimal(text[: exponent.start()]):
            raise NumberOutOfRange(f"exponent beyond {MAX_EXPONENT}")
        return None
    try:
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        return None


def _is_decimal(mantissa: str) -> bool:
    try:
        Fraction(mantissa)
    except (ValueError, ZeroDivisionError):
        return False
    return True
