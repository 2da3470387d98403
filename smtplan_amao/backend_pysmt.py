"""The pysmt back end: the solver-agnostic path (same vocabulary as the z3 back end).

Terms are built with pysmt's formula manager in a private environment, so two
planners in one process never share state; the solver is any pysmt solver name
(only ``z3`` is installed here, so verdicts come through a different API).
"""

from __future__ import annotations

import io
import warnings
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from pysmt.environment import Environment
from pysmt.smtlib.script import smtlibscript_from_formula
from pysmt.typing import BOOL, INT, REAL

Term = Any


class PysmtBackend:
    name = "pysmt"

    def __init__(self, preprocess: Any = False, options: Any = (), solver_name: str = "z3") -> None:
        # pysmt hands the formula to the solver as it is: no z3 tactics, no z3 parameters
        self.preprocess = preprocess
        self.env = Environment()
        self.mgr = self.env.formula_manager
        self.solver_name = solver_name
        self.solver = self.env.factory.Solver(name=solver_name, logic=None)
        self.assertions: list[Term] = []
        self.names: set[str] = set()  # every variable made: the formula's (size())
        self.reason = ""  # why the last check was unknown
        self.true = self.mgr.TRUE()
        self.false = self.mgr.FALSE()

    def real(self, name: str) -> Term:
        self.names.add(name)
        return self.mgr.Symbol(name, REAL)

    def boolean(self, name: str) -> Term:
        self.names.add(name)
        return self.mgr.Symbol(name, BOOL)

    def integer_as_real(self, name: str) -> Term:
        self.names.add(name)
        return self.mgr.ToReal(self.mgr.Symbol(name, INT))

    def num(self, value: Fraction | int) -> Term:
        return self.mgr.Real(Fraction(value))

    def add(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.num(0)
        return items[0] if len(items) == 1 else self.mgr.Plus(list(items))

    def mul(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.num(1)
        return items[0] if len(items) == 1 else self.mgr.Times(list(items))

    def div(self, a: Term, b: Term) -> Term:
        # A divisor that is 0 in some state is built too (its guard, divisor != 0, is
        # false there): pysmt's warning about it says nothing to our users.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            return self.mgr.Div(a, b)

    def ite(self, cond: Term, then: Term, other: Term) -> Term:
        return self.mgr.Ite(cond, then, other)

    def and_(self, items: Sequence[Term]) -> Term:
        return self.mgr.And(list(items))

    def or_(self, items: Sequence[Term]) -> Term:
        return self.mgr.Or(list(items))

    def not_(self, item: Term) -> Term:
        return self.mgr.Not(item)

    def implies(self, a: Term, b: Term) -> Term:
        return self.mgr.Implies(a, b)

    def iff(self, a: Term, b: Term) -> Term:
        return self.mgr.Iff(a, b) if a.get_type() == BOOL else self.mgr.Equals(a, b)

    def cmp(self, op: str, a: Term, b: Term) -> Term:
        m = self.mgr
        table = {"<": m.LT, "<=": m.LE, "=": m.Equals, ">=": m.GE, ">": m.GT}
        if op in table:
            return table[op](a, b)
        return m.Not(m.Equals(a, b))

    def constrain(self, term: Term) -> None:
        self.assertions.append(term)
        self.solver.add_assertion(term)

    can_reseed = False  # pysmt's factory sets no random seed: no restarts

    def reseed(self, seed: int) -> None:
        raise NotImplementedError("the pysmt back end has no restarts")

    def reset(self) -> None:
        self.solver = self.env.factory.Solver(name=self.solver_name, logic=None)
        self.assertions = []

    def check(self, assumptions: Sequence[Term], timeout_s: float | None) -> str:
        native = getattr(self.solver, "z3", None)
        if timeout_s is not None and native is not None:
            native.set("timeout", max(1, int(timeout_s * 1000)))
        self.reason = ""
        try:
            result = self.solver.solve(list(assumptions))
        except Exception:  # pysmt raises SolverReturnedUnknownResultError on timeouts
            self.reason = native.reason_unknown() if native is not None else "unknown"
            return "unknown"
        return "sat" if result else "unsat"

    def value(self, term: Term) -> Fraction | float | bool:
        """Exact value in the last model: Fraction for rationals, float if irrational."""
        try:
            val = self.solver.get_value(term).constant_value()
            return val if isinstance(val, bool) else Fraction(val)
        except Exception:  # an algebraic value pysmt cannot convert: ask z3 directly
            import z3

            native = self.solver.z3.model().eval(self.solver.converter.convert(term), True)
            guess = Fraction(native.approx(40).as_fraction()).limit_denominator(10**15)
            exact = z3.simplify(native == z3.RealVal(str(guess), native.ctx))
            return guess if z3.is_true(exact) else float(native.approx(20).as_fraction())

    def to_smt2(self, assumptions: Sequence[Term]) -> str:
        formula = self.mgr.And(list(self.assertions) + list(assumptions))
        buf = io.StringIO()
        smtlibscript_from_formula(formula).serialize(buf, daggify=True)
        return buf.getvalue()

    def size(self) -> tuple[int, int]:
        """(variables made, assertions): see the z3 back end's ``size``."""
        return len(self.names), len(self.assertions)

    def walked_size(self) -> int:
        return len(self.mgr.And(list(self.assertions)).get_free_variables())
