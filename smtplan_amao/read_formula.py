"""Readers for conditions and numeric expressions, with reference checks (effects:
:mod:`read_effect`)."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from . import syntax as S
from .exact_number import NumberOutOfRange, exact_number
from .read_common import (
    Context,
    check_declared_types,
    expect_atom,
    expect_list,
    function_signature,
    head_of,
    read_typed_list,
    types_compatible,
    types_overlap,
)
from .sexp import SAtom, SExpr, SList

COMPARISONS = ("<", "<=", "=", ">=", ">")
ARITHMETIC = ("+", "-", "*", "/")
# functions of other PDDL dialects that have no polynomial form
MATH_FUNCTIONS = ("sin", "cos", "tan", "sqrt", "exp", "log", "abs", "min", "max")
MAX_POWER = 32  # (^ e n) is expanded into a product of n factors
MAX_DEGREE = 64  # nested powers beyond this would expand into huge polynomials


@dataclass(frozen=True)
class Scope:
    """What names mean here: the domain plus the typed terms (variables, objects)."""

    domain: S.Domain
    terms: dict[str, tuple[str, ...]]

    def with_params(self, params: list[S.Param], ctx: Context) -> Scope:
        check_declared_types(self.domain, params, ctx)
        return Scope(self.domain, {**self.terms, **{p.name: p.types for p in params}})


def parse_number(
    text: str, where: SExpr | None = None, ctx: Context | None = None
) -> Fraction | None:
    """The number ``text`` exactly, None if it is none; with ``where`` and ``ctx``, a
    number with an absurd exponent (``1e999999999``) is an input error there."""
    try:
        return exact_number(text)
    except NumberOutOfRange as exc:
        if where is None or ctx is None:
            return None
        raise ctx.error(f"number out of range: {exc}", where, expected="a number") from exc


def read_term(node: SExpr, ctx: Context, scope: Scope) -> tuple[str, tuple[str, ...]]:
    atom = expect_atom(node, ctx, "a variable or an object name")
    if atom.text not in scope.terms:
        kind = "variable" if atom.text.startswith("?") else "object or constant"
        raise ctx.error(
            f"undeclared {kind} '{atom.raw}'", atom, expected="a parameter, a constant or an object"
        )
    return atom.text, scope.terms[atom.text]


def read_args(node: SList, sig: S.Signature, ctx: Context, scope: Scope) -> tuple[str, ...]:
    args = node.items[1:]
    if len(args) != len(sig.params):
        raise ctx.error(
            f"wrong number of arguments for '{sig.name}'",
            node,
            expected=f"{len(sig.params)} argument(s)",
            found=f"{len(args)}",
        )
    names = []
    for arg_node, param in zip(args, sig.params, strict=True):
        name, types = read_term(arg_node, ctx, scope)
        if not types_compatible(scope.domain, types, param.types):
            wanted, given = " or ".join(param.types), " or ".join(types)
            if not types_overlap(scope.domain, types, param.types):
                raise ctx.error(
                    f"type mismatch for argument {param.name} of '{sig.name}'",
                    arg_node,
                    expected=f"type {wanted}",
                    found=f"'{name}' of type {given}",
                )
            # a wider type than declared, as published domains often write: objects of
            # both types fit, the others give atoms the domain never meant (harmless)
            ctx.warn(
                f"argument {param.name} of '{sig.name}' is declared {wanted}; '{name}' has"
                f" the wider type {given}",
                arg_node.pos,
            )
        names.append(name)
    return tuple(names)


def read_condition(node: SExpr, ctx: Context, scope: Scope) -> S.Formula:
    lst = expect_list(node, ctx, "a condition such as '(and ...)' or '(p ?x)'")
    head = head_of(lst)
    if head is None:
        if not lst.items:
            return S.Constant(True)
        raise ctx.error("expected a condition", lst, expected="'(and ...)' or '(p ?x)'")
    if head in ("and", "or", "not", "imply"):
        args = tuple(read_condition(a, ctx, scope) for a in lst.items[1:])
        if (head == "not" and len(args) != 1) or (head == "imply" and len(args) != 2):
            raise ctx.error(
                f"wrong number of operands for '{head}'",
                lst,
                expected="1" if head == "not" else "2",
                found=str(len(args)),
            )
        return S.Connective(head, args)
    if head in ("forall", "exists"):
        return _read_quantified(lst, ctx, scope)
    if head in COMPARISONS:
        return _read_comparison(lst, ctx, scope)
    if head in scope.domain.predicates:
        sig = scope.domain.predicates[head]
        return S.PredRef(head, read_args(lst, sig, ctx, scope), lst.pos)
    if head == "preference":
        raise ctx.unsupported("preferences (PDDL3)", lst)
    if head in ("at", "over"):
        raise ctx.unsupported("timed conditions (durative actions)", lst)
    raise ctx.error(
        f"undeclared predicate '{lst.items[0].raw}'",
        lst.items[0],
        expected="a predicate declared in :predicates or a connective",
    )


def _read_quantified(lst: SList, ctx: Context, scope: Scope) -> S.Formula:
    if len(lst.items) != 3:
        raise ctx.error(f"malformed '{head_of(lst)}'", lst, expected="(forall (?x - t) condition)")
    params = read_typed_list(expect_list(lst.items[1], ctx, "a parameter list").items, ctx, True)
    inner = scope.with_params(params, ctx)
    return S.Quantified(head_of(lst), tuple(params), read_condition(lst.items[2], ctx, inner))


def _read_comparison(lst: SList, ctx: Context, scope: Scope) -> S.Formula:
    if len(lst.items) != 3:
        raise ctx.error(
            f"wrong number of operands for '{lst.items[0].raw}'",
            lst,
            expected="2",
            found=str(len(lst.items) - 1),
        )
    left, right = lst.items[1], lst.items[2]
    if head_of(lst) == "=" and _is_term(left, scope) and _is_term(right, scope):
        return S.Equality(read_term(left, ctx, scope)[0], read_term(right, ctx, scope)[0])
    if head_of(lst) == "=":
        _check_object_names(left, right, ctx, scope)
    return S.Comparison(
        head_of(lst), read_num(left, ctx, scope), read_num(right, ctx, scope), lst.pos
    )


def _is_term(node: SExpr, scope: Scope) -> bool:
    return isinstance(node, SAtom) and node.text in scope.terms


def _check_object_names(left: SExpr, right: SExpr, ctx: Context, scope: Scope) -> None:
    """``(= ?x name)`` compares objects: a ``name`` that is not a term is undeclared."""
    for term, other in ((left, right), (right, left)):
        if not _is_term(term, scope) or not isinstance(other, SAtom):
            continue
        if parse_number(other.text) is None and other.text not in scope.domain.functions:
            raise ctx.error(
                f"undeclared {'variable' if other.text[:1] == '?' else 'constant'} '{other.raw}'",
                other,
                expected="a constant declared in :constants, an object or a parameter",
            )


def read_num(node: SExpr, ctx: Context, scope: Scope, allow_time: bool = False) -> S.NumExpr:
    if isinstance(node, SAtom):
        return _read_num_atom(node, ctx, scope, allow_time)
    head = head_of(node)
    if head in ARITHMETIC:
        args = tuple(read_num(a, ctx, scope, allow_time) for a in node.items[1:])
        if head == "-" and len(args) == 1:
            return S.Neg(args[0])
        if len(args) < 2:
            raise ctx.error(
                f"too few operands for '{head}'", node, expected="2 or more", found=str(len(args))
            )
        return S.BinOp(head, args, node.pos)
    sig = function_signature(scope.domain, head, ctx, node.pos) if head else None
    if sig is not None:
        return S.FluentRef(sig.name, read_args(node, sig, ctx, scope), node.pos)
    if head == "^":
        return _read_power(node, ctx, scope, allow_time)
    if head in MATH_FUNCTIONS:
        return _read_math(node, ctx, scope, allow_time)
    found = node.items[0] if node.items else node
    if head and head[0].isalpha() and head not in scope.domain.predicates:
        raise ctx.error(  # a name, but no function of the domain: say which
            f"undeclared function '{found.raw}'",
            found,
            expected="a function declared in :functions, a number or (+ - * /)",
        )
    raise ctx.error(
        "expected a numeric expression", found, expected="a number, a function term or (+ - * /)"
    )


def _read_math(node: SList, ctx: Context, scope: Scope, allow_time: bool) -> S.NumExpr:
    """A function of another dialect: kept for the grounder, which folds it when its
    arguments are constant (static functions, numbers) and refuses it otherwise."""
    head = head_of(node)
    args = tuple(read_num(a, ctx, scope, allow_time) for a in node.items[1:])
    wanted = "2 or more" if head in ("min", "max") else "1"
    if (len(args) < 2) if head in ("min", "max") else (len(args) != 1):
        raise ctx.error(
            f"wrong number of operands for '{head}'", node, expected=wanted, found=str(len(args))
        )
    if any(mentions_time(a) for a in args):
        raise ctx.unsupported(f"'#t' inside the function '{head}' (no polynomial form)", node)
    return S.MathCall(head, args, node.pos)


def _read_power(node: SList, ctx: Context, scope: Scope, allow_time: bool) -> S.NumExpr:
    """``(^ e n)`` with a constant natural exponent, expanded as a product."""
    if len(node.items) != 3:
        raise ctx.error("malformed '^'", node, expected="(^ expression n)")
    exponent = parse_number(getattr(node.items[2], "text", ""), node.items[2], ctx)
    if exponent is None or exponent.denominator != 1 or not 0 <= exponent <= MAX_POWER:
        raise ctx.unsupported(
            f"'^' with an exponent that is not a natural number <= {MAX_POWER}", node
        )
    base = read_num(node.items[1], ctx, scope, allow_time)
    if degree_bound(base) * exponent > MAX_DEGREE:
        raise ctx.unsupported(f"a polynomial of degree above {MAX_DEGREE}", node)
    if exponent == 0:
        return S.Num(Fraction(1))
    if exponent == 1:
        return base
    return S.BinOp("*", (base,) * int(exponent), node.pos)


def _read_num_atom(node: SAtom, ctx: Context, scope: Scope, allow_time: bool) -> S.NumExpr:
    if node.text == "#t":
        if not allow_time:
            raise ctx.error(
                "'#t' outside a continuous effect",
                node,
                expected="#t only in a process's increase/decrease",
            )
        return S.TimeRef(node.pos)
    value = parse_number(node.text, node, ctx)
    if value is not None:
        return S.Num(value)
    sig = scope.domain.functions.get(node.text)
    if sig is not None and not sig.params:
        ctx.warn(f"0-ary function '{node.raw}' written without parentheses", node.pos)
        return S.FluentRef(node.text, (), node.pos)
    raise ctx.error(
        "expected a numeric expression", node, expected="a number, a function term or (+ - * /)"
    )


def degree_bound(expr: S.NumExpr) -> int:
    """An upper bound on the degree of ``expr`` as a polynomial (a quotient or a
    function call counts as one variable of degree its arguments')."""
    if isinstance(expr, S.Num):
        return 0
    if isinstance(expr, S.Neg):
        return degree_bound(expr.arg)
    if isinstance(expr, S.BinOp):
        degrees = [degree_bound(a) for a in expr.args]
        return sum(degrees) if expr.op in ("*", "/") else max(degrees)
    if isinstance(expr, S.MathCall):
        return max([1, *(degree_bound(a) for a in expr.args)])
    return 1


def mentions_time(expr: S.NumExpr) -> bool:
    """Does ``#t`` occur in ``expr``?"""
    if isinstance(expr, S.TimeRef):
        return True
    if isinstance(expr, S.BinOp):
        return any(mentions_time(a) for a in expr.args)
    return isinstance(expr, S.Neg) and mentions_time(expr.arg)
