"""Derived predicates (PDDL 2.2 ``:derived``), read here and expanded by the grounder.

``(:derived (p ?x - t) body)`` says that ``(p a)`` holds in a state exactly when
``body`` with ``?x = a`` does. Without recursion that is a definition, so the grounder
replaces every ground ``(p a)`` by its ground body (:meth:`Grounder.condition`), and the
validator, the encoder and every analysis see ordinary conditions. A derived predicate
must be declared in ``:predicates`` (a head that is not is declared from the rule, with
a warning), and no effect or initial fact may set it. A predicate that depends on itself
(a transitive closure, say) needs a fixpoint at every state: named as unsupported.
"""

from __future__ import annotations

from . import syntax as S
from .errors import InputError, UnsupportedFeature
from .read_common import Context, expect_list, expect_name, read_typed_list
from .read_formula import Scope, read_condition
from .sexp import SList


def read_derived(domain: S.Domain, lst: SList, ctx: Context) -> None:
    if len(lst.items) != 3:
        raise ctx.error(
            "expected a derived predicate", lst, expected="(:derived (p ?x - type) condition)"
        )
    head = expect_list(lst.items[1], ctx, "the derived atom, such as (p ?x - type)")
    if not head.items:
        raise ctx.error("derived predicate without a name", head, expected="(p ?x - type)")
    name = expect_name(head.items[0], ctx, "a predicate name").text
    dctx = ctx.enter(f"derived {name}")
    params = tuple(read_typed_list(head.items[1:], dctx.enter("parameters"), True))
    if name in domain.derived:
        raise dctx.error(
            "a second rule for a derived predicate (one rule each is supported)",
            lst,
            expected="one (:derived ...) per predicate; join the bodies with 'or'",
        )
    declared = domain.predicates.get(name)
    if declared is None:
        dctx.warn(f"derived predicate '{name}' not in :predicates; declared here", head.pos)
        domain.predicates[name] = S.Signature(name, params, head.pos)
    elif len(declared.params) != len(params):
        raise dctx.error(
            "the derived atom's arity differs from its declaration",
            head,
            expected=f"{len(declared.params)} parameters",
            found=str(len(params)),
        )
    scope = Scope(domain, {**domain.constants}).with_params(list(params), dctx)
    body = read_condition(lst.items[2], dctx.enter("condition"), scope)
    domain.derived[name] = S.Derived(name, params, body, lst.pos)


def check_derived(domain: S.Domain, changed: set[str], ctx: Context) -> None:
    """No effect sets a derived predicate; none depends on itself."""
    for name, rule in sorted(domain.derived.items()):
        if name in changed:
            raise ctx.error(
                f"the derived predicate '{name}' is changed by an effect",
                rule.pos,
                expected="effects on basic predicates only (PDDL 2.2)",
            )
    for name in sorted(domain.derived):
        cycle = _cycle(domain, name, (name,))
        if cycle:
            feature = f"recursive derived predicates ({' -> '.join(cycle)})"
            raise UnsupportedFeature(
                f"unsupported PDDL+ feature: {feature}", domain.derived[name].pos, ctx.trail
            )


def refuse_derived_facts(domain: S.Domain, problem: S.Problem) -> None:
    """A derived atom follows from the state: an initial (or timed) fact may not set it."""
    timed = [t.effect.atom for t in problem.timed_facts if isinstance(t.effect, S.Literal_)]
    for fact in [*problem.init_facts, *timed]:
        if fact.name in domain.derived:
            raise InputError(
                f"the derived predicate '{fact.name}' in :init",
                fact.pos,
                expected="initial facts of basic predicates (a derived one follows from them)",
            )


def _cycle(domain: S.Domain, name: str, path: tuple[str, ...]) -> tuple[str, ...]:
    for used in sorted(derived_in(domain.derived[name].body, set(domain.derived))):
        if used == path[0]:
            return (*path, used)
        if used not in path:
            found = _cycle(domain, used, (*path, used))
            if found:
                return found
    return ()


def derived_in(f: S.Formula, names: set[str]) -> set[str]:
    """The derived predicates that formula ``f`` reads."""
    if isinstance(f, S.PredRef):
        return {f.name} & names
    if isinstance(f, S.Connective):
        return set().union(*(derived_in(a, names) for a in f.args))
    if isinstance(f, S.Quantified):
        return derived_in(f.body, names)
    return set()
