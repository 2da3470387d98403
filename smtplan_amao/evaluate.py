"""The one evaluator of expressions, conditions and effects over an exact state.

Every back end that needs to know what a ground expression is worth in a concrete
state (the validator, instance generators, trajectory sampling) goes through
:func:`value`, :func:`holds` and :func:`apply_effects`.

Effects follow PDDL: all right-hand sides and ``when`` conditions are evaluated in
the state *before* the effects, deletes apply before adds (so an atom both added
and deleted ends up true), increases/decreases on one fluent add up, and two
effects that cannot be reconciled (two different ``assign`` values, or an
``assign`` mixed with an ``increase`` on the same fluent) raise
:class:`EffectConflict`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from math import isqrt
from typing import Any

from . import ir
from .errors import InputError
from .identity import by_identity
from .poly import Poly
from .roots import Num, exact_sign, normalize, num_str


class UndefinedFluent(InputError):
    """An expression reads a numeric fluent that has no value."""


class EffectConflict(InputError):
    """Two simultaneous effects write the same fluent incompatibly."""


@dataclass(frozen=True)
class State:
    """Boolean atoms that are true, plus exact values of the numeric fluents."""

    true: frozenset[str] = frozenset()
    values: Mapping[str, Num] = field(default_factory=dict)

    def __hash__(self) -> int:
        return hash((self.true, tuple(sorted((k, str(v)) for k, v in self.values.items()))))

    def with_values(self, updates: Mapping[str, Num]) -> State:
        merged = dict(self.values)
        merged.update(updates)
        return State(self.true, merged)

    def to_json(self) -> dict[str, Any]:
        return {
            "true": sorted(self.true),
            "values": {k: num_str(v) for k, v in sorted(self.values.items())},
        }

    def describe(self) -> str:
        atoms = " ".join(sorted(self.true)) or "(none)"
        nums = ", ".join(f"{k} = {num_str(v)}" for k, v in sorted(self.values.items()))
        return f"true: {atoms}\nvalues: {nums or '(none)'}"


def initial_state(task: ir.Task) -> State:
    return State(frozenset(task.init_true), {k: Fraction(v) for k, v in task.init_values.items()})


def value(poly: Poly, state: State) -> Num:
    """Exact value of ``poly`` in ``state``; UndefinedFluent if a fluent has no value."""
    try:  # (a linear polynomial, mostly a threshold, is read straight from the state)
        return normalize(poly.evaluate(state.values))
    except KeyError as missing:  # only the state is looked up
        name = missing.args[0]
        raise UndefinedFluent(f"fluent {name} has no value", found=str(poly)) from None


_SIGN_TESTS: dict[str, Callable[[Any], bool]] = {
    "<": lambda s: s < 0,
    "<=": lambda s: s <= 0,
    "=": lambda s: s == 0,
    ">=": lambda s: s >= 0,
    ">": lambda s: s > 0,
    "!=": lambda s: s != 0,
}


def compare_holds(op: ir.CompareOp, sign: int) -> bool:
    """Truth of ``x OP 0`` given the exact sign of ``x``."""
    return _SIGN_TESTS[op](sign)


def holds(cond: ir.Condition, state: State) -> bool:
    """Exact truth of a ground condition."""
    return holds_with(cond, state, lambda c: exact_sign(value(c.expr, state)))


class ExactSigns:
    """``sign_of(compare)`` exactly in ``state``, each expression evaluated once (the
    preconditions of a ground task share most of their comparisons: one per link and
    threshold, read by dozens of processes). ``zeros`` counts the answers 0: a condition
    whose reading met none has the same truth just after now, whatever the motion (a
    non-zero comparison keeps its sign for a while), so only the others need the flow."""

    def __init__(self, state: State) -> None:
        self.state = state
        self.memo: dict[Poly, int] = {}
        self.zeros = 0

    def __call__(self, cmp: ir.Compare) -> int:
        found = self.memo.get(cmp.expr)
        if found is None:
            found = self.memo[cmp.expr] = exact_sign(value(cmp.expr, self.state))
        if found == 0:
            self.zeros += 1
        return found

    def holds(self, cond: ir.Condition) -> tuple[bool, bool]:
        """The exact truth of ``cond`` and whether its reading met a comparison at 0."""
        before = self.zeros
        truth = holds_with(cond, self.state, self)
        return truth, self.zeros > before


def exact_signs(state: State) -> ExactSigns:
    """The exact signs of comparisons in ``state`` (see :class:`ExactSigns`)."""
    return ExactSigns(state)


def holds_with(cond: ir.Condition, state: State, sign_of: Any) -> bool:
    """Truth of ``cond`` where ``sign_of(compare)`` gives each comparison's sign."""
    return _compiled(cond)(state.true, sign_of)


Test = Callable[[frozenset[str], Any], bool]  # (true atoms, sign_of) -> truth


@by_identity()
def _compiled(cond: ir.Condition) -> Test:
    """``cond`` as a closure, built once per condition object (the simulator asks the
    same preconditions at every cascade level: no dispatch on the tree each time)."""
    return _compile(cond)


def _compile(cond: ir.Condition) -> Test:
    if isinstance(cond, ir.Truth):
        value = cond.value
        return lambda true, sign_of: value
    if isinstance(cond, ir.Atom):
        name = cond.name
        return lambda true, sign_of: name in true
    if isinstance(cond, ir.Compare):
        compare, sign_test = cond, _SIGN_TESTS[cond.op]
        return lambda true, sign_of: sign_test(sign_of(compare))
    if isinstance(cond, ir.Not):
        inner = _compiled(cond.item)
        return lambda true, sign_of: not inner(true, sign_of)
    if isinstance(cond, (ir.And, ir.Or)):
        parts, decisive = tuple(_part(c) for c in cond.items), isinstance(cond, ir.Or)

        def junction(true: frozenset[str], sign_of: Any) -> bool:
            for kind, item, test in parts:  # left to right, stopping once the value is known
                if kind is _ATOM:
                    truth = item in true
                elif kind is _COMPARE:
                    truth = test(sign_of(item))
                else:
                    truth = item(true, sign_of)
                if truth is decisive:
                    return decisive
            return not decisive

        return junction
    raise TypeError(f"not a condition: {cond!r}")


_ATOM, _COMPARE, _OTHER = "atom", "compare", "other"


def _part(cond: ir.Condition) -> tuple[str, Any, Any]:
    """A junction's item, its two commonest kinds read inline (the preconditions of a
    32-link task are a thousand conjunctions of atoms and comparisons, read at every
    cascade level: a call per item was most of the validator's time there)."""
    if isinstance(cond, ir.Atom):
        return _ATOM, cond.name, None
    if isinstance(cond, ir.Compare):
        return _COMPARE, cond, _SIGN_TESTS[cond.op]
    return _OTHER, _compiled(cond), None


@by_identity()  # (the simulator asks it of every live precondition at every step)
def compares_in(cond: ir.Condition) -> tuple[ir.Compare, ...]:
    """Every comparison in a condition tree (for root finding)."""
    if isinstance(cond, ir.Compare):
        return (cond,)
    if isinstance(cond, ir.Not):
        return compares_in(cond.item)
    if isinstance(cond, (ir.And, ir.Or)):
        return tuple(c for item in cond.items for c in compares_in(item))
    return ()


def flatten_effects(effects: Iterable[ir.Effect], state: State) -> list[ir.Effect]:
    """Unconditional effects left after deciding every ``when`` in ``state``."""
    out: list[ir.Effect] = []
    for eff in effects:
        if isinstance(eff, ir.ConditionalEffect):
            if holds(eff.condition, state):
                out.extend(flatten_effects(eff.effects, state))
        else:
            out.append(eff)
    return out


def apply_effects(effects: Iterable[ir.Effect], state: State) -> State:
    """The state after applying ``effects`` simultaneously to ``state``."""
    flat = flatten_effects(effects, state)
    deletes = {e.atom for e in flat if isinstance(e, ir.BoolEffect) and not e.value}
    adds = {e.atom for e in flat if isinstance(e, ir.BoolEffect) and e.value}
    numeric = [e for e in flat if isinstance(e, ir.NumericEffect)]
    true = (state.true - deletes) | adds
    return State(frozenset(true), {**state.values, **_numeric_updates(numeric, state)})


def _numeric_updates(effects: list[ir.NumericEffect], state: State) -> dict[str, Num]:
    by_fluent: dict[str, list[ir.NumericEffect]] = {}
    for eff in effects:
        by_fluent.setdefault(eff.fluent, []).append(eff)
    return {f: _combine(f, effs, state) for f, effs in by_fluent.items()}


def _combine(fluent: str, effects: list[ir.NumericEffect], state: State) -> Num:
    ops = {e.op for e in effects}
    rhs = [value(e.expr, state) for e in effects]
    if ops == {"assign"}:
        if any(exact_sign(normalize(r - rhs[0])) for r in rhs[1:]):
            raise EffectConflict(f"two different values assigned to {fluent} at once")
        return rhs[0]
    if "assign" in ops:
        raise EffectConflict(f"assign and {sorted(ops - {'assign'})} on {fluent} at once")
    old = value(Poly.var(fluent), state)
    if ops <= {"increase", "decrease"}:
        deltas = [r if e.op == "increase" else -r for e, r in zip(effects, rhs, strict=True)]
        return normalize(old + sum(deltas, Fraction(0)))
    if len(effects) == 1:
        factor = rhs[0]
        if effects[0].op == "scale-down":
            if exact_sign(factor) == 0:
                raise EffectConflict(f"scale-down of {fluent} by zero")
            return normalize(old / factor)
        return normalize(old * factor)
    raise EffectConflict(f"{sorted(ops)} combined on {fluent} at once")


def show_condition(cond: ir.Condition) -> str:
    """PDDL-like text of a ground condition, e.g. ``(>= (angle l1 v) 360)``."""
    if isinstance(cond, ir.Truth):
        return "true" if cond.value else "false"
    if isinstance(cond, ir.Atom):
        return cond.name
    if isinstance(cond, ir.Compare):
        rhs = -cond.expr.constant_value()
        lhs = cond.expr + rhs
        return f"({cond.op} {_show_poly(lhs)} {num_str(rhs)})"
    if isinstance(cond, ir.Not):
        return f"(not {show_condition(cond.item)})"
    word = "and" if isinstance(cond, ir.And) else "or"
    return f"({word} {' '.join(show_condition(c) for c in cond.items)})"


def _show_poly(poly: Poly) -> str:
    return str(poly) if poly.terms else "0"


def failing_part(cond: ir.Condition, state: State) -> ir.Condition:
    """The first conjunct (recursively) that is false in ``state``; ``cond`` otherwise."""
    if isinstance(cond, ir.And):
        for item in cond.items:
            if not holds(item, state):
                return failing_part(item, state)
    return cond


def fold_math(name: str, args: list[Fraction]) -> Fraction | None:
    """The exact value of a dialect function at rational arguments (None if irrational)."""
    if name == "abs":
        return abs(args[0])
    if name in ("min", "max"):
        return min(args) if name == "min" else max(args)
    if name == "sqrt" and args[0] >= 0:
        num, den = isqrt(args[0].numerator), isqrt(args[0].denominator)
        root = Fraction(num, den)
        return root if root * root == args[0] else None
    exact_at_zero = {"sin": 0, "tan": 0, "exp": 1, "cos": 1}
    if name in exact_at_zero and args[0] == 0:
        return Fraction(exact_at_zero[name])
    return Fraction(0) if name == "log" and args[0] == 1 else None
