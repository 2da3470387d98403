"""Domain reader: ``(define (domain NAME) ...)`` into :class:`syntax.Domain`."""

from __future__ import annotations

from . import syntax as S
from .changed import changed_names
from .read_case import case_clash, clash_message
from .read_common import (
    Context,
    check_declared_types,
    expect_atom,
    expect_list,
    expect_name,
    head_of,
    keyword_fields,
    read_typed_list,
    sections,
)
from .read_constraint import compile_invariants, read_constraint
from .read_derived import check_derived, read_derived
from .read_durative import changing_functions, compile_durative
from .read_effect import read_effects
from .read_formula import Scope, read_condition
from .sexp import SAtom, SList, read_single

SECTIONS = (
    ":requirements",
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":action",
    ":process",
    ":event",
    ":durative-action",
    ":derived",
    ":constraints",
    ":constraint",
)
UNSUPPORTED_SECTIONS = {
    ":constraints": "trajectory constraints (:constraints)",
}


def read_domain(text: str, filename: str) -> tuple[S.Domain, Context]:
    ctx = Context(("domain",))
    root = read_root(text, filename, "domain", ctx)
    clash = case_clash(root)
    if clash is not None:  # two names would merge into one: keep the case of names
        ctx.warn(*clash_message(clash))
        root = read_single(text, filename, "domain", [], [], fold_case=False)  # warned above
    name = _read_header(root, ctx, "domain")
    domain = S.Domain(name=name, filename=filename, case_sensitive=clash is not None)
    ctx = Context((f"domain {name}",), ctx.warnings)
    saw_requirements = False
    constraints: list = []
    timed: list[SList] = []
    for key, lst in sections(root, ctx, SECTIONS, "domain", "(:predicates ...)"):
        saw_requirements |= key == ":requirements"
        if key == ":constraint":
            constraints.append(read_constraint(lst, ctx))
        elif key == ":durative-action":
            timed.append(lst)
        else:
            _read_section(domain, key, lst, ctx)
    constraints += _compile_durative(domain, timed, ctx)
    compile_invariants(domain, constraints, ctx, _read_operator)
    check_derived(domain, changed_names(domain.operators)[0], ctx)
    if not saw_requirements:
        ctx.warn("domain has no :requirements section; reading it as PDDL+", root.pos)
    return domain, ctx


def _compile_durative(domain: S.Domain, timed: list[SList], ctx: Context) -> list:
    """Durative actions as start action, process and end action (read_durative)."""
    changing = changing_functions(domain, timed)
    invariants = []
    seen = [(o.kind, o.name, o.pos) for o in domain.operators]
    for lst in timed:
        if len(lst.items) > 1 and isinstance(lst.items[1], SAtom):
            _check_once("durative action", lst.items[1].text, lst, seen, ctx)
            seen.append(("durative action", lst.items[1].text, lst.pos))
        operators, more = compile_durative(domain, lst, ctx, changing)
        for op in operators:
            domain.operators.append(_read_operator(domain, op.items[0].text[1:], op, ctx))
        invariants += more
    return invariants


def _check_once(kind: str, name: str, lst: SList, seen: list[tuple], ctx: Context) -> None:
    """An operator name already taken by one of ``seen`` (kind, name, pos) is an error:
    a plan's step could not say which one it means."""
    first = next((s for s in seen if s[1] == name), None)
    if first is not None:
        raise ctx.error(
            f"{kind} '{name}' is defined twice (first as {first[0]} at "
            f"{first[2].line}:{first[2].col})",
            lst.items[1],
            expected="one definition per operator name",
        )


def read_root(text: str, filename: str, what: str, ctx: Context, fold_case: bool = True) -> SList:
    """The file's one top-level list; a trailing ')' too many is only a warning."""
    stray: list = []
    joined: list = []
    split: list = []
    root = read_single(text, filename, what, stray, joined, fold_case, split)
    for pos in stray:
        ctx.warn(f"')' too many after the end of the {what} ignored", pos)
    _warn_once(ctx, joined, "'? name' read as the variable '?name', as VAL reads it")
    _warn_once(ctx, split, "'word?name' read as 'word ?name', as VAL reads it")
    return root


def _warn_once(ctx: Context, places: list, message: str) -> None:
    """One warning for a quirk met at ``places``, at the first of them."""
    if places:
        more = f" ({len(places)} places, the first here)" if len(places) > 1 else ""
        ctx.warn(message + more, places[0])


def _read_header(root: SList, ctx: Context, kind: str) -> str:
    if head_of(root) != "define":
        raise ctx.error(
            f"a {kind} must start with 'define'",
            root.items[0] if root.items else root,
            expected="'define'",
        )
    if len(root.items) < 2:
        raise ctx.error(f"missing ({kind} NAME)", root, expected=f"({kind} NAME)")
    header = expect_list(root.items[1], ctx, f"({kind} NAME)")
    if head_of(header) != kind or len(header.items) != 2:
        raise ctx.error(f"expected ({kind} NAME)", header, expected=f"({kind} NAME)")
    return expect_name(header.items[1], ctx, f"a {kind} name").text


def _read_section(domain: S.Domain, key: str, lst: SList, ctx: Context) -> None:
    body = lst.items[1:]
    if key == ":requirements":
        domain.requirements = tuple(
            expect_atom(r, ctx, "a requirement such as :typing").text for r in body
        )
    elif key == ":types":
        _read_types(domain, lst, ctx.enter("types"))
    elif key == ":constants":
        params = read_typed_list(body, ctx.enter("constants"), variables=False)
        check_declared_types(domain, params, ctx.enter("constants"))
        domain.constants.update({p.name: p.types for p in params})
    elif key in (":predicates", ":functions"):
        _read_signatures(domain, key, lst, ctx.enter(key[1:]))
    elif key in (":action", ":process", ":event"):
        op = _read_operator(domain, key[1:], lst, ctx)
        _check_once(op.kind, op.name, lst, [(o.kind, o.name, o.pos) for o in domain.operators], ctx)
        domain.operators.append(op)
    elif key == ":derived":
        read_derived(domain, lst, ctx)
    else:
        raise ctx.unsupported(f"{UNSUPPORTED_SECTIONS[key]}, section {key}", lst)


def _read_types(domain: S.Domain, lst: SList, ctx: Context) -> None:
    params = read_typed_list(lst.items[1:], ctx, variables=False)
    for p in params:
        parents = tuple(t for t in p.types if t != p.name)
        domain.types[p.name] = tuple(sorted(set(domain.types.get(p.name, ()) + parents)))
    for p in params:
        for parent in p.types:
            if parent != "object" and parent not in domain.types:
                domain.types[parent] = ("object",)


def _read_signatures(domain: S.Domain, key: str, lst: SList, ctx: Context) -> None:
    items = list(lst.items[1:])
    target = domain.predicates if key == ":predicates" else domain.functions
    i = 0
    while i < len(items):
        decl = expect_list(items[i], ctx, "a declaration such as '(p ?x - t)'")
        name = expect_name(decl.items[0] if decl.items else decl, ctx, "a name").text
        params = read_typed_list(decl.items[1:], ctx.enter(name), variables=True)
        check_declared_types(domain, params, ctx.enter(name))
        if name in target:
            first = target[name].pos
            ctx.warn(
                f"{key[1:-1]} '{name}' declared twice (first at {first.line}:{first.col}): "
                "the later declaration is used",
                decl.pos,
            )
        target[name] = S.Signature(name, tuple(params), decl.pos)
        i += 1
        # function declarations may carry a result type: (f ?x) - number
        if key == ":functions" and i < len(items) and getattr(items[i], "text", "") == "-":
            result = (
                expect_atom(items[i + 1], ctx, "a function type such as 'number'")
                if i + 1 < len(items)
                else None
            )
            if result is None or result.text != "number":
                raise ctx.unsupported("non-numeric function type", items[i])
            i += 2
        elif key == ":functions" and i < len(items) and getattr(items[i], "text", "") == "-number":
            i += 1


# the parts of a durative action A compiled into A@start, A@run, A@end, A@over-all-violated
_DURATIVE_PARTS = {
    "start": "at start",
    "run": "its continuous effects",
    "end": "at end",
    "over-all-violated": "over all",
}


def _operator_step(kind: str, name: str) -> str:
    """The breadcrumb of an operator: a compiled part named after its durative action."""
    base, _, part = name.partition("@")
    if part in _DURATIVE_PARTS:
        return f"durative-action {base} ({_DURATIVE_PARTS[part]})"
    return f"{kind} {name}"


def _read_operator(domain: S.Domain, kind: str, lst: SList, ctx: Context) -> S.Operator:
    if len(lst.items) < 2:
        raise ctx.error(f"{kind} without a name", lst, expected=f"(:{kind} NAME ...)")
    name = expect_name(lst.items[1], ctx, f"an {kind} name").text
    octx = ctx.enter(_operator_step(kind, name))
    fields = keyword_fields(lst, octx, (":parameters", ":precondition", ":effect"))
    params = (
        read_typed_list(
            expect_list(fields[":parameters"], octx, "a parameter list").items,
            octx.enter("parameters"),
            True,
        )
        if ":parameters" in fields
        else []
    )
    scope = Scope(domain, {**domain.constants}).with_params(params, octx)
    pre = S.Constant(True)
    if ":precondition" in fields:
        pre = read_condition(fields[":precondition"], octx.enter("precondition"), scope)
    effects = ()
    if ":effect" in fields:
        effects = read_effects(fields[":effect"], octx.enter("effect"), scope, kind)
    return S.Operator(kind, name, tuple(params), pre, effects, lst.pos)
