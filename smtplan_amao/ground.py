"""Grounding: lifted syntax into the ground IR, folding static predicates and functions."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from fractions import Fraction
from itertools import product

from . import ir
from . import syntax as S
from .changed import changed_names, continuous_names
from .errors import InputError, UnsupportedFeature
from .evaluate import compare_holds, fold_math
from .poly import Poly
from .read_common import supertypes
from .read_derived import refuse_derived_facts
from .simplify import conj, disj, divisors_defined, negate
from .split_rates import flatten

Binding = dict[str, str]


def bound_name(ref: S.PredRef | S.FluentRef, binding: Binding) -> str:
    """The ground name of an atom or fluent term under a binding of its variables."""
    return ground_name(ref.name, tuple(binding.get(a, a) for a in ref.args))


class _Undefined(Exception):
    """A static function without an initial value was read."""


class UndefinedValue(Exception):
    """An effect reads a static function that has no initial value."""


def ground_name(name: str, args: tuple[str, ...]) -> str:
    return "(" + " ".join((name, *args)) + ")"


class Grounder:
    def __init__(self, domain: S.Domain, problem: S.Problem) -> None:
        self.domain, self.problem = domain, problem
        self.dynamic_preds, self.dynamic_funcs = changed_names(
            domain.operators, tuple(t.effect for t in problem.timed_facts)
        )
        self.continuous_funcs = continuous_names(domain.operators)
        self.expanded: dict[str, ir.Condition] = {}  # ground derived atom -> its ground body
        self.instant = False  # grounding what is evaluated at one instant (at_instant)
        self.objects = {**domain.constants, **problem.objects}
        refuse_derived_facts(domain, problem)
        self.facts = {ground_name(f.name, f.args) for f in problem.init_facts}
        self.values = {
            ground_name(v.fluent.name, v.fluent.args): v.value for v in problem.init_values
        }
        for head in sorted(domain.zero_init):  # the clocks of compiled durative actions
            sig = domain.functions[head]
            for objs in product(*(self.objects_of(p.types) for p in sig.params)):
                self.values.setdefault(ground_name(head, objs), Fraction(0))

    # -- objects and bindings -------------------------------------------------
    def objects_of(self, types: tuple[str, ...]) -> list[str]:
        wanted = set(types)
        return sorted(
            o
            for o, ts in self.objects.items()
            if "object" in wanted or any(supertypes(self.domain, t) & wanted for t in ts)
        )

    def bindings(self, params: tuple[S.Param, ...], pre: S.Formula) -> Iterator[Binding]:
        """All bindings, pruned early by the static atoms of the precondition."""
        checks = _static_conjuncts(pre, self.dynamic_preds | set(self.domain.derived))
        domains = [self.objects_of(p.types) for p in params]
        yield from self._extend({}, params, domains, checks)

    def _extend(self, binding: Binding, params, domains, checks) -> Iterator[Binding]:
        if len(binding) == len(params):
            yield dict(binding)
            return
        param = params[len(binding)]
        for obj in domains[len(binding)]:
            binding[param.name] = obj
            if all(self._static_ok(c, binding) for c in checks):
                yield from self._extend(binding, params, domains, checks)
            del binding[param.name]

    def _static_ok(self, atom: S.PredRef, binding: Binding) -> bool:
        if any(a.startswith("?") and a not in binding for a in atom.args):
            return True
        return bound_name(atom, binding) in self.facts

    # -- formulas -------------------------------------------------------------
    def condition(self, f: S.Formula, b: Binding) -> ir.Condition:
        if isinstance(f, S.Constant):
            return ir.Truth(f.value)
        if isinstance(f, S.PredRef):
            name = bound_name(f, b)
            if f.name in self.domain.derived:
                return self._derived(f, name, b)
            if f.name in self.dynamic_preds:
                return ir.Atom(name)
            return ir.Truth(name in self.facts)
        if isinstance(f, S.Equality):
            return ir.Truth(b.get(f.left, f.left) == b.get(f.right, f.right))
        if isinstance(f, S.Comparison):
            return self._comparison(f, b)
        if isinstance(f, S.Quantified):
            parts = [
                self.condition(
                    f.body, {**b, **dict(zip([p.name for p in f.params], objs, strict=True))}
                )
                for objs in product(*(self.objects_of(p.types) for p in f.params))
            ]
            return conj(parts) if f.quantifier == "forall" else disj(parts)
        return self._connective(f, b)

    def _derived(self, f: S.PredRef, name: str, b: Binding) -> ir.Condition:
        """A derived atom is its rule's body, grounded once per atom (no recursion:
        :func:`smtplan_amao.read_derived.check_derived`)."""
        if name not in self.expanded:
            rule = self.domain.derived[f.name]
            args = [b.get(a, a) for a in f.args]
            binding = dict(zip([p.name for p in rule.params], args, strict=True))
            with self.at_instant(False):  # an expansion serves every context
                self.expanded[name] = self.condition(rule.body, binding)
        return self.expanded[name]

    def _connective(self, f: S.Connective, b: Binding) -> ir.Condition:
        parts = [self.condition(a, b) for a in f.args]
        if f.op == "and":
            return conj(parts)
        if f.op == "or":
            return disj(parts)
        if f.op == "not":
            return negate(parts[0])
        return disj([negate(parts[0]), parts[1]])

    def _comparison(self, f: S.Comparison, b: Binding) -> ir.Condition:
        try:
            expr = self.num(f.left, b) - self.num(f.right, b)
        except _Undefined:
            return ir.FALSE  # a comparison on an undefined value is false
        if expr.is_constant():
            return ir.Truth(compare_holds(f.op, expr.constant_value()))
        return conj([*divisors_defined([expr]), ir.Compare(f.op, expr)])

    def num(self, e: S.NumExpr, b: Binding) -> Poly:
        if isinstance(e, S.Num):
            return Poly.const(e.value)
        if isinstance(e, S.FluentRef):
            name = bound_name(e, b)
            if e.name in self.dynamic_funcs:
                return Poly.var(name)
            if name not in self.values:
                raise _Undefined(name)
            return Poly.const(self.values[name])
        if isinstance(e, S.Neg):
            return -self.num(e.arg, b)
        if isinstance(e, S.BinOp):
            return self._binop(e, b)
        if isinstance(e, S.MathCall):
            return self._math(e, b)
        raise InputError("'#t' outside a continuous effect")

    def _math(self, e: S.MathCall, b: Binding) -> Poly:
        """``abs``, ``min``, ``max`` and an exact ``sqrt`` of constant arguments."""
        args = [self.num(a, b) for a in e.args]
        moving = next((str(a) for a in args if not a.is_constant()), None)
        if moving is not None:
            raise UnsupportedFeature(
                f"unsupported PDDL+ feature: the function '{e.name}' of a value that can"
                " change (no polynomial form)",
                e.pos,
                found=f"({e.name} ... {moving} ...)",
            )
        value = fold_math(e.name, [a.constant_value() for a in args])
        if value is None:
            raise UnsupportedFeature(
                f"unsupported PDDL+ feature: the function '{e.name}' with an irrational or"
                " undefined value",
                e.pos,
                found=f"({e.name} {' '.join(str(a) for a in args)})",
            )
        return Poly.const(value)

    def _binop(self, e: S.BinOp, b: Binding) -> Poly:
        args = [self.num(a, b) for a in e.args]
        result = args[0]
        for arg in args[1:]:
            if e.op == "+":
                result = result + arg
            elif e.op == "-":
                result = result - arg
            elif e.op == "*":
                result = result * arg
            elif not arg.is_constant():
                result = result * self._reciprocal(arg, e)
            elif arg.constant_value() == 0:
                raise InputError("division by zero", e.pos, found=f"(/ ... {arg})")
            else:
                result = result.divide_by_constant(arg.constant_value())
        return result

    @contextmanager
    def at_instant(self, instant: bool = True) -> Iterator[None]:
        """Ground what is evaluated at one instant only (an action's precondition, a
        discrete effect, the goal), where a divisor may change continuously."""
        saved, self.instant = self.instant, instant
        try:
            yield
        finally:
            self.instant = saved

    def _reciprocal(self, den: Poly, e: S.BinOp) -> Poly:
        """``1/den``: exact on every interval only while ``den`` is constant there, so a
        divisor that a process or a durative action changes continuously is refused
        where it is watched over an interval (its quotient is not polynomial in time)."""
        moving = sorted(f for f in den.variables() if fluent_head(f) in self.continuous_funcs)
        if moving and not self.instant:
            raise UnsupportedFeature(
                "unsupported PDDL+ feature: division by a fluent that changes continuously",
                e.pos,
                found=f"(/ ... {den}) with {moving[0]} changed by a continuous effect",
            )
        return Poly.reciprocal(den)

    # -- effects --------------------------------------------------------------
    def effects(self, items: tuple[S.EffectItem, ...], b: Binding, rates: list) -> list:
        out: list[ir.Effect] = []
        for item in items:
            if isinstance(item, S.Literal_):
                out.append(ir.BoolEffect(bound_name(item.atom, b), item.positive))
            elif isinstance(item, S.Assignment):
                out.append(
                    ir.NumericEffect(
                        self._fluent(item.fluent, b), item.op, self.defined(item.expr, b)
                    )
                )
            elif isinstance(item, S.ContinuousEffect):
                rate = self.defined(item.rate, b) * item.sign
                rates.append(ir.RateTerm(self._fluent(item.fluent, b), rate, item.pos))
            elif isinstance(item, S.When):
                out.extend(self._when(item, b, rates))
            else:
                for objs in product(*(self.objects_of(p.types) for p in item.params)):
                    inner = {**b, **dict(zip([p.name for p in item.params], objs, strict=True))}
                    out.extend(self.effects(item.effects, inner, rates))
        return out

    def _when(self, item: S.When, b: Binding, rates: list) -> list:
        cond = self.condition(item.condition, b)
        if cond == ir.FALSE:
            return []
        inner_rates: list = []
        effects = self.effects(item.effects, b, inner_rates)
        rates.extend(flatten(cond, inner_rates))  # a process splits on ``cond`` (split_rates)
        if not effects:
            return []
        cond = conj([cond, *effects_defined(effects, [])])
        return effects if cond == ir.TRUE else [ir.ConditionalEffect(cond, tuple(effects))]

    def _fluent(self, ref: S.FluentRef, b: Binding) -> str:
        return bound_name(ref, b)

    def defined(self, e: S.NumExpr, b: Binding) -> Poly:
        """``e`` as a polynomial; UndefinedValue when it reads a static function that
        has no initial value."""
        try:
            return self.num(e, b)
        except _Undefined as exc:
            raise UndefinedValue(exc.args[0]) from None


def _static_conjuncts(pre: S.Formula, dynamic: set[str]) -> list[S.PredRef]:
    if isinstance(pre, S.PredRef):
        return [] if pre.name in dynamic else [pre]
    if isinstance(pre, S.Connective) and pre.op == "and":
        return [c for a in pre.args for c in _static_conjuncts(a, dynamic)]
    return []


def fluent_head(fluent: str) -> str:
    """The function or predicate name of a ground term: ``(angle l1 v)`` gives ``angle``."""
    return fluent[1:-1].split(" ", 1)[0]


def written_exprs(effects: list[ir.Effect], rates: list[ir.RateTerm]) -> list[Poly]:
    """The values that unconditional effects and rates write (whose divisors must be
    non-zero for the operator to apply)."""
    out = [e.expr for e in effects if isinstance(e, ir.NumericEffect)]
    return out + [r.rate for r in rates]


def effects_defined(effects: list[ir.Effect], rates: list[ir.RateTerm]) -> list[ir.Condition]:
    """Guards without which the unconditional effects have no value: every divisor,
    and the factor of a ``scale-down``, is non-zero."""
    guards = divisors_defined(written_exprs(effects, rates))
    for e in effects:
        if isinstance(e, ir.NumericEffect) and e.op == "scale-down":
            guard = ir.Compare("!=", e.expr)
            if guard not in guards:
                guards.append(guard)
    return guards
