"""Goals that no settled state satisfies: a wrap fluent compared beyond its range.

A wrap fluent ``x`` (:mod:`smtplan_amao.encode_wrap`: only wrap events write it, their
tokens restored at once by reset events) lies in ``[lo, hi]`` in every state where no
event is enabled: above ``hi`` with the token the upward wrap is enabled, without the
token the reset is. The goal is checked in such a state (after the cascade at the end
time), so a top-level goal conjunct such as ``x > 359.8`` with ``hi = 359`` never holds,
whatever the plan: the paper's P6_i5 asks exactly that. The search would only end at
``--bound-max`` or the time limit; this check answers "no plan" at once, with the reason.
"""

from __future__ import annotations

from fractions import Fraction

from . import ir
from .encode_flows import polynomial_part, vector_field
from .encode_wrap import Wrap, find_wraps, settles_in_range
from .evaluate import compare_holds, show_condition
from .roots import exact_sign
from .simplify import conjuncts


def unreachable_goal(task: ir.Task, max_degree: int) -> str | None:
    """Why the goal cannot hold in any settled state (None when this check sees no reason)."""
    moving = polynomial_part(task)[0].processes  # a wrap fluent moves polynomially
    wraps = find_wraps(task, vector_field(moving), max_degree)
    for item in conjuncts(task.goal):
        if not isinstance(item, ir.Compare) or len(item.expr.variables()) != 1:
            continue
        (x,) = item.expr.variables()
        wrap = wraps.get(x)
        if wrap is None or not item.expr.is_linear() or not settles_in_range(task, wrap):
            continue
        if not _can_hold(item, x, wrap):
            lo = wrap.lo if wrap.down else "-inf"
            hi = wrap.hi if wrap.up else "+inf"
            return (
                f"the goal's {show_condition(item)} cannot hold once the wrap events of {x} "
                f"have settled ({x} stays within [{lo}, {hi}])"
            )
    return None


def _can_hold(cmp: ir.Compare, x: str, wrap: Wrap) -> bool:
    """Is ``cmp`` (linear in ``x`` alone) true for some ``x`` in the settled range? The
    range is closed (a wrap at ``x >= hi`` leaves ``x < hi``: larger, still sound)."""
    if cmp.op == "!=":
        return True

    def at(v: Fraction | None) -> Fraction | None:
        return None if v is None else cmp.expr.evaluate({x: v})

    slope = at(Fraction(1)) - at(Fraction(0))
    lo, hi = at(wrap.lo if wrap.down else None), at(wrap.hi if wrap.up else None)
    if slope == 0:
        return compare_holds(cmp.op, exact_sign(at(Fraction(0))))
    low, high = (lo, hi) if slope > 0 else (hi, lo)  # the expression's ends; None: unbounded
    if cmp.op in (">", ">="):
        return high is None or compare_holds(cmp.op, exact_sign(high))
    if cmp.op in ("<", "<="):
        return low is None or compare_holds(cmp.op, exact_sign(low))
    return (low is None or low <= 0) and (high is None or high >= 0)  # "="
