"""Problem reader: ``(define (problem NAME) (:domain D) ...)`` into :class:`syntax.Problem`."""

from __future__ import annotations

from . import syntax as S
from .read_common import (
    Context,
    check_declared_types,
    expect_atom,
    expect_list,
    expect_name,
    function_signature,
    head_of,
    read_typed_list,
    sections,
)
from .read_domain import _read_header, read_root
from .read_formula import Scope, parse_number, read_args, read_condition, read_num
from .sexp import SAtom, SList

SECTIONS = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric", ":constraints")


def read_problem(text: str, filename: str, domain: S.Domain, ctx: Context) -> S.Problem:
    root = read_root(text, filename, "problem", ctx, fold_case=not domain.case_sensitive)
    name = _read_header(root, Context(("problem",), ctx.warnings), "problem")
    pctx = Context((f"problem {name}",), ctx.warnings)
    problem = S.Problem(name=name, domain_name="", filename=filename)
    found = {}
    for key, lst in sections(root, pctx, SECTIONS, "problem", "(:init ...)"):
        if key == ":constraints":
            raise pctx.unsupported("problem :constraints", lst)
        found[key] = lst
    _read_domain_ref(problem, found, domain, pctx, root)
    if ":requirements" in found:
        problem.requirements = tuple(
            expect_atom(r, pctx, "a requirement").text for r in found[":requirements"].items[1:]
        )
    scope = _read_objects(problem, found.get(":objects"), domain, pctx.enter("objects"))
    if ":init" in found:
        _read_init(problem, found[":init"], scope, pctx.enter("init"))
    if ":goal" not in found:
        raise pctx.error("problem has no :goal", root, expected="(:goal condition)", found="none")
    goal = found[":goal"]
    if len(goal.items) != 2:
        raise pctx.error("malformed :goal", goal, expected="(:goal condition)")
    problem.goal = read_condition(goal.items[1], pctx.enter("goal"), scope)
    if ":metric" in found:
        problem.metric = _read_metric(found[":metric"], scope, pctx.enter("metric"))
    return problem


def _read_domain_ref(
    problem: S.Problem, sections: dict, domain: S.Domain, ctx: Context, root: SList
) -> None:
    ref = sections.get(":domain")
    if ref is None or len(ref.items) != 2:
        where = root.pos if ref is None else ref
        raise ctx.error("missing (:domain NAME)", where, expected="(:domain NAME)")
    problem.domain_name = expect_name(ref.items[1], ctx, "a domain name").text
    if problem.domain_name != domain.name:
        ctx.warn(
            f"problem names domain '{problem.domain_name}' but the domain file defines "
            f"'{domain.name}'",
            ref.pos,
        )


def _read_objects(problem: S.Problem, lst: SList | None, domain: S.Domain, ctx: Context) -> Scope:
    params = read_typed_list(lst.items[1:], ctx, variables=False) if lst else []
    check_declared_types(domain, params, ctx)
    for p in params:
        if p.name in domain.constants:
            ctx.warn(f"object '{p.name}' repeats a domain constant; using the constant", p.pos)
            continue
        problem.objects[p.name] = p.types
    return Scope(domain, {**domain.constants, **problem.objects})


def _read_init(problem: S.Problem, lst: SList, scope: Scope, ctx: Context) -> None:
    for item in lst.items[1:]:
        fact = expect_list(item, ctx, "an init fact '(p a b)' or '(= (f a) v)'")
        if head_of(fact) == "at" and len(fact.items) == 3 and _is_number(fact.items[1]):
            time = parse_number(fact.items[1].text, fact.items[1], ctx)
            inner = expect_list(fact.items[2], ctx, "an init fact")
            if time != 0:
                _read_timed_fact(problem, time, inner, scope, ctx)
                continue
            fact = inner  # (at 0 f) is just f
        _read_init_fact(problem, fact, scope, ctx)


def _read_timed_fact(problem: S.Problem, time, fact: SList, scope: Scope, ctx: Context) -> None:
    """``(at t f)``: ``f`` as an effect at time ``t`` (an atom, its negation or a value)."""
    if time < 0:
        raise ctx.error("timed initial literal at a negative time", fact, expected="a time >= 0")
    negative = head_of(fact) == "not" and len(fact.items) == 2
    target = expect_list(fact.items[1], ctx, "an atom '(p a)'") if negative else fact
    scratch = S.Problem(name="", domain_name="", filename=problem.filename)
    _read_init_fact(scratch, target, scope, ctx)
    for atom in scratch.init_facts:
        effect = S.Literal_(atom, not negative)
        problem.timed_facts.append(S.TimedFact(time, effect, fact.pos))
    for value in scratch.init_values:
        effect = S.Assignment("assign", value.fluent, S.Num(value.value), fact.pos)
        problem.timed_facts.append(S.TimedFact(time, effect, fact.pos))


def _read_init_fact(problem: S.Problem, fact: SList, scope: Scope, ctx: Context) -> None:
    head = head_of(fact)
    predicates = scope.domain.predicates
    if head == "=":
        _read_init_value(problem, fact, scope, ctx)
    elif head == "not" and len(fact.items) == 2:
        ctx.warn("negative init literal ignored (the initial state is closed-world)", fact.pos)
    elif head in predicates and len(fact.items) - 1 != len(predicates[head].params):
        ctx.warn(
            f"init fact '{head}' with {len(fact.items) - 1} argument(s) ignored: "
            f"the domain declares {len(predicates[head].params)}",
            fact.pos,
        )
    elif head in predicates:
        args = read_args(fact, predicates[head], ctx, scope)
        problem.init_facts.append(S.PredRef(head, args, fact.pos))
    elif head is not None and not head.startswith(":"):
        ctx.warn(f"init fact of undeclared predicate '{head}' ignored", fact.pos)
    else:
        raise ctx.error("expected an init fact", fact, expected="(p a b) or (= (f a) v)")


def _is_number(node) -> bool:
    return parse_number(getattr(node, "text", "")) is not None


def _read_init_value(problem: S.Problem, fact: SList, scope: Scope, ctx: Context) -> None:
    if len(fact.items) != 3:
        raise ctx.error("malformed numeric init", fact, expected="(= (f a) number)")
    target = fact.items[1]
    if isinstance(target, SAtom) and target.text in scope.domain.functions:
        ctx.warn(f"0-ary function '{target.raw}' written without parentheses", target.pos)
        target = SList((target,), target.pos)
    target = expect_list(target, ctx, "a function term '(f a)'")
    sig = function_signature(scope.domain, head_of(target) or "", ctx, target.pos)
    if sig is None:
        ctx.warn(f"value of undeclared function '{head_of(target)}' ignored", target.pos)
        return
    name = sig.name
    args = read_args(target, sig, ctx, scope)
    value_node = fact.items[2]
    value = parse_number(getattr(value_node, "text", ""), value_node, ctx)
    if value is None:
        raise ctx.error("initial value must be a number", value_node, expected="a number")
    problem.init_values.append(S.InitValue(S.FluentRef(name, args, target.pos), value))


def _read_metric(
    lst: SList, scope: Scope, ctx: Context
) -> tuple[str, S.NumExpr | None, str] | None:
    if len(lst.items) != 3:
        raise ctx.error("malformed :metric", lst, expected="(:metric minimize expression)")
    direction = expect_atom(lst.items[1], ctx, "minimize or maximize").text
    if direction not in ("minimize", "maximize"):
        raise ctx.error("bad metric direction", lst.items[1], expected="minimize or maximize")
    body = lst.items[2]
    text = _render(body)
    if isinstance(body, SList) and head_of(body) == "total-time" or text == "total-time":
        if "total-time" not in scope.domain.functions:
            return direction, None, text
        # a fluent of the domain's own that shadows the plan's end time
        ctx.warn(
            "the domain declares a function 'total-time': the metric is that fluent, "
            "not the plan's end time",
            body.pos,
        )
    elif "total-time" not in scope.domain.functions and _mentions_total_time(body):
        # a plan is still a plan: only the optimisation is left out, and said so
        ctx.warn(
            f"unsupported PDDL+ feature: a metric that combines (total-time) with other "
            f"terms, {text}: ignored (--optimize metric has nothing to optimise)",
            body.pos,
        )
        return None
    return direction, read_num(body, ctx, scope), text


def _mentions_total_time(node) -> bool:
    if isinstance(node, SList):
        return any(_mentions_total_time(item) for item in node.items)
    return node.raw == "total-time"


def _render(node) -> str:
    if isinstance(node, SList):
        return "(" + " ".join(_render(i) for i in node.items) + ")"
    return node.raw
