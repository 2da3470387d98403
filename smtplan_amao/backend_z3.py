"""The z3 back end: terms and an incremental solver through z3's native API.

A back end offers the same small vocabulary to the encoder (see
:class:`smtplan_amao.backends.Backend`): variables, exact rational constants, sums,
products, if-then-else, Boolean connectives and comparisons, plus an incremental
solver that checks under assumptions and reads exact model values.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import z3

Term = Any
PREPROCESS = ("simplify", "propagate-values", "solve-eqs")


class Z3Backend:
    name = "z3"

    def __init__(self, preprocess: bool = False) -> None:
        self.preprocess = preprocess
        self.ctx = z3.Context()
        self.solver = self._new_solver()
        self.assertions: list[Term] = []
        self.reason = ""  # why the last check was unknown
        self.true = z3.BoolVal(True, self.ctx)
        self.false = z3.BoolVal(False, self.ctx)

    def _new_solver(self) -> z3.Solver:
        """With ``preprocess``, a solver that first simplifies, propagates values and
        eliminates the defined variables (``v = expr``, of which the encoding has many).
        It re-runs the tactic at every check, so it is not incremental inside z3."""
        if self.preprocess:
            return z3.Then(*PREPROCESS, "smt", ctx=self.ctx).solver()
        return z3.Solver(ctx=self.ctx)

    # -- terms ----------------------------------------------------------------
    def real(self, name: str) -> Term:
        return z3.Real(name, self.ctx)

    def boolean(self, name: str) -> Term:
        return z3.Bool(name, self.ctx)

    def integer_as_real(self, name: str) -> Term:
        """A real term constrained to integer values (only the decoder's last resort)."""
        return z3.ToReal(z3.Int(name, self.ctx))

    def num(self, value: Fraction | int) -> Term:
        value = Fraction(value)
        return z3.RealVal(f"{value.numerator}/{value.denominator}", self.ctx)

    def add(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.num(0)
        return items[0] if len(items) == 1 else z3.Sum(list(items))

    def mul(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.num(1)
        return items[0] if len(items) == 1 else z3.Product(list(items))

    def ite(self, cond: Term, then: Term, other: Term) -> Term:
        return z3.If(cond, then, other, self.ctx)

    def and_(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.true
        return items[0] if len(items) == 1 else z3.And(list(items))

    def or_(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.false
        return items[0] if len(items) == 1 else z3.Or(list(items))

    def not_(self, item: Term) -> Term:
        return z3.Not(item, self.ctx)

    def implies(self, a: Term, b: Term) -> Term:
        return z3.Implies(a, b, self.ctx)

    def iff(self, a: Term, b: Term) -> Term:
        return a == b

    def cmp(self, op: str, a: Term, b: Term) -> Term:
        if op == "<":
            return a < b
        if op == "<=":
            return a <= b
        if op == "=":
            return a == b
        if op == ">=":
            return a >= b
        if op == ">":
            return a > b
        return a != b

    # -- solving --------------------------------------------------------------
    def constrain(self, term: Term) -> None:
        self.assertions.append(term)
        self.solver.add(term)

    def reset(self) -> None:
        """Drop every assertion (a fresh solver, same terms)."""
        self.solver = self._new_solver()
        self.assertions = []

    def check(self, assumptions: Sequence[Term], timeout_s: float | None) -> str:
        if timeout_s is not None:
            self.solver.set("timeout", max(1, int(timeout_s * 1000)))
        self.reason = ""
        result = self.solver.check(*assumptions)
        if result == z3.unknown:
            self.reason = self.solver.reason_unknown()
        if result == z3.sat:
            self._model = self.solver.model()
            return "sat"
        return "unsat" if result == z3.unsat else "unknown"

    def value(self, term: Term) -> Fraction | float | bool:
        """Exact value in the last model: Fraction for rationals, float if irrational."""
        val = self._model.eval(term, model_completion=True)
        if z3.is_true(val) or z3.is_false(val):
            return bool(z3.is_true(val))
        if z3.is_rational_value(val):
            return Fraction(val.numerator_as_long(), val.denominator_as_long())
        if z3.is_algebraic_value(val):
            guess = Fraction(val.approx(40).as_fraction()).limit_denominator(10**15)
            if z3.is_true(z3.simplify(val == self.num(guess))):
                return guess  # a rational value in algebraic form
            return float(val.approx(20).as_fraction())
        return float(val.as_fraction())

    def to_smt2(self, assumptions: Sequence[Term]) -> str:
        solver = z3.Solver(ctx=self.ctx)
        for term in self.assertions:
            solver.add(term)
        for term in assumptions:
            solver.add(term)
        return solver.to_smt2()

    def size(self) -> tuple[int, int]:
        """(number of variables, number of assertions) of the current formula."""
        names: set[str] = set()
        seen: set[int] = set()
        stack = list(self.assertions)
        while stack:
            term = stack.pop()
            key = term.get_id()
            if key in seen:
                continue
            seen.add(key)
            if z3.is_const(term) and term.decl().kind() == z3.Z3_OP_UNINTERPRETED:
                names.add(term.decl().name())
            stack.extend(term.children())
        return len(names), len(self.assertions)
