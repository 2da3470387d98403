"""The z3 back end: terms and an incremental solver through z3's native API.

A back end offers the same small vocabulary to the encoder (see
:class:`smtplan_amao.backends.Backend`): variables, exact rational constants, sums,
products, if-then-else, Boolean connectives and comparisons, plus an incremental
solver that checks under assumptions and reads exact model values.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import z3

from .errors import InputError

Term = Any
INTERRUPT_GRACE_S = 0.5  # after z3's own timeout, the interrupt of a check that missed it
PREPROCESS = ("simplify", "propagate-values", "solve-eqs")
_COMPARE = {
    "<": z3.Z3_mk_lt,
    "<=": z3.Z3_mk_le,
    "=": z3.Z3_mk_eq,
    ">=": z3.Z3_mk_ge,
    ">": z3.Z3_mk_gt,
}


_HELD: list[z3.Context] = []  # every context this process made that may still be used


def new_context() -> z3.Context:
    """A fresh z3 context. The cycle collector finalises the objects of one garbage
    cycle in any order, and z3 aborts the process when a context is deleted before
    objects of it (seen once in the test suite: ``Z3_del_context`` from a collection).
    So each context is held here and released only when nothing else refers to it:
    every term and solver holds its context, so none of them is left by then."""
    # references to a context held only here: the list, the loop name, getrefcount's own
    _HELD[:] = [c for c in _HELD if sys.getrefcount(c) > 3]
    ctx = z3.Context()
    _HELD.append(ctx)
    return ctx


class Z3Backend:
    name = "z3"

    can_reseed = True

    def __init__(
        self, preprocess: bool | Sequence[str] = False, options: Sequence[tuple[str, Any]] = ()
    ) -> None:
        """``preprocess``: True for the tactics ``PREPROCESS``, or the tactics by name;
        ``options``: parameters of z3's ``smt`` solver (``arith.propagation_mode``...)."""
        self.tactics = PREPROCESS if preprocess is True else tuple(preprocess or ())
        self.preprocess = bool(self.tactics)
        self.options = dict(options)
        self.seed = 0
        self.ctx = new_context()
        self.solver = self._new_solver()
        self.assertions: list[Term] = []
        self.names: set[str] = set()  # every variable made: the formula's (size())
        self.reason = ""  # why the last check was unknown
        self._real_sort, self._bool_sort = z3.RealSort(self.ctx), z3.BoolSort(self.ctx)
        self.true = z3.BoolVal(True, self.ctx)
        self.false = z3.BoolVal(False, self.ctx)
        self._nums: dict[Fraction, Term] = {}  # the encoding reads a few constants often

    def _new_solver(self) -> z3.Solver:
        """With ``preprocess``, a solver that first simplifies, propagates values and
        eliminates the defined variables (``v = expr``, of which the encoding has many).
        It re-runs the tactic at every check, so it is not incremental inside z3."""
        params = {**self.options, **({"random_seed": self.seed} if self.seed else {})}
        try:
            if self.preprocess:
                smt = z3.With("smt", ctx=self.ctx, **params) if params else "smt"
                return z3.Then(*self.tactics, smt, ctx=self.ctx).solver()
            solver = z3.Solver(ctx=self.ctx)
            for name, value in params.items():
                solver.set(name, value)
            return solver
        except z3.Z3Exception as exc:  # a preset's z3_options or tactics z3 does not know
            first = str(exc).split("\\n")[0].lstrip("b'\"")
            raise InputError(
                "z3 refused the encoding's solver settings",
                expected="z3 smt parameters and tactics",
                found=first,
            ) from None

    # -- terms ----------------------------------------------------------------
    def real(self, name: str) -> Term:
        self.names.add(name)
        return z3.ArithRef(self._const(name, self._real_sort), self.ctx)

    def boolean(self, name: str) -> Term:
        self.names.add(name)
        return z3.BoolRef(self._const(name, self._bool_sort), self.ctx)

    def _const(self, name: str, sort: z3.SortRef) -> Any:
        # as z3.Real and z3.Bool make it (the same term), less the checks and the sort
        # made again each time (thousands of activity and firing variables per bound)
        ref = self.ctx.ref()
        return z3.Z3_mk_const(ref, z3.Z3_mk_string_symbol(ref, name), sort.ast)

    def integer_as_real(self, name: str) -> Term:
        """A real term constrained to integer values (only the decoder's last resort)."""
        self.names.add(name)
        return z3.ToReal(z3.Int(name, self.ctx))

    def num(self, value: Fraction | int) -> Term:
        found = self._nums.get(value)
        if found is None:
            exact = Fraction(value)
            found = z3.RealVal(f"{exact.numerator}/{exact.denominator}", self.ctx)
            self._nums[exact] = found
        return found

    # Terms are built through z3's C API: the Python operators re-check and coerce
    # every argument, which was most of the encoding time on 12-link problems.
    def _ast(self, term: Any) -> Any:
        if isinstance(term, z3.ExprRef):
            return term.as_ast()
        if isinstance(term, bool):
            return (self.true if term else self.false).as_ast()
        return self.num(term).as_ast()

    def _array(self, items: Sequence[Term]) -> tuple[int, Any]:
        asts = [t.as_ast() if isinstance(t, z3.ExprRef) else self._ast(t) for t in items]
        return len(asts), (z3.Ast * len(asts))(*asts)

    def _bool(self, ast: Any) -> Term:
        return z3.BoolRef(ast, self.ctx)

    def add(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.num(0)
        if len(items) == 1:
            return items[0]
        return z3.ArithRef(z3.Z3_mk_add(self.ctx.ref(), *self._array(items)), self.ctx)

    def mul(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.num(1)
        if len(items) == 1:
            return items[0]
        return z3.ArithRef(z3.Z3_mk_mul(self.ctx.ref(), *self._array(items)), self.ctx)

    def div(self, a: Term, b: Term) -> Term:
        return z3.ArithRef(z3.Z3_mk_div(self.ctx.ref(), self._ast(a), self._ast(b)), self.ctx)

    def ite(self, cond: Term, then: Term, other: Term) -> Term:
        ast = z3.Z3_mk_ite(self.ctx.ref(), self._ast(cond), self._ast(then), self._ast(other))
        # the sort is the branches' (Boolean or real here): no asking z3 for it
        boolean = isinstance(then, (z3.BoolRef, bool))
        return self._bool(ast) if boolean else z3.ArithRef(ast, self.ctx)

    def and_(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.true
        if len(items) == 1:
            return items[0]
        return self._bool(z3.Z3_mk_and(self.ctx.ref(), *self._array(items)))

    def or_(self, items: Sequence[Term]) -> Term:
        if not items:
            return self.false
        if len(items) == 1:
            return items[0]
        return self._bool(z3.Z3_mk_or(self.ctx.ref(), *self._array(items)))

    def not_(self, item: Term) -> Term:
        return self._bool(z3.Z3_mk_not(self.ctx.ref(), self._ast(item)))

    def implies(self, a: Term, b: Term) -> Term:
        return self._bool(z3.Z3_mk_implies(self.ctx.ref(), self._ast(a), self._ast(b)))

    def iff(self, a: Term, b: Term) -> Term:
        return self._bool(z3.Z3_mk_eq(self.ctx.ref(), self._ast(a), self._ast(b)))

    def cmp(self, op: str, a: Term, b: Term) -> Term:
        ref, x, y = self.ctx.ref(), self._ast(a), self._ast(b)
        if op == "!=":
            return self._bool(z3.Z3_mk_not(ref, z3.Z3_mk_eq(ref, x, y)))
        return self._bool(_COMPARE[op](ref, x, y))

    # -- solving --------------------------------------------------------------
    def constrain(self, term: Term) -> None:
        self.assertions.append(term)
        self._assert(self.solver, term)

    def _assert(self, solver: z3.Solver, term: Term) -> None:
        # straight to the C API: ``Solver.add`` flattens, casts and sort-checks every
        # argument (7% of a 12-link run); the encoder's terms are Boolean already
        z3.Z3_solver_assert(self.ctx.ref(), solver.solver, self._ast(term))

    def reset(self) -> None:
        """Drop every assertion (a fresh solver, same terms)."""
        self.solver = self._new_solver()
        self.assertions = []

    def reseed(self, seed: int) -> None:
        """A fresh solver with another random seed and the same assertions: a restart
        (z3's run times on these formulas are heavy-tailed)."""
        self.seed = seed
        self.solver = self._new_solver()
        for term in self.assertions:
            self._assert(self.solver, term)

    def check(self, assumptions: Sequence[Term], timeout_s: float | None) -> str:
        if timeout_s is not None:
            self.solver.set("timeout", max(1, int(timeout_s * 1000)))
        self.reason = ""
        # z3's own timeout is not watched everywhere (nonlinear arithmetic of high
        # degree); an interrupt a little later answers "unknown" all the same
        watchdog = None
        if timeout_s is not None:
            watchdog = threading.Timer(timeout_s + INTERRUPT_GRACE_S, self.ctx.interrupt)
            watchdog.daemon = True
            watchdog.start()
        try:
            result = self.solver.check(*assumptions)
        finally:
            if watchdog is not None:
                watchdog.cancel()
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
        """(number of variables, number of assertions) of the current formula. Every
        variable the encoder makes is asserted about, so the names made are the
        formula's; walking the formula instead cost 40% of a run (tests check both agree)."""
        return len(self.names), len(self.assertions)

    def walked_size(self) -> int:
        """The variables found by walking every assertion (slow: for the tests)."""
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
        return len(names)
