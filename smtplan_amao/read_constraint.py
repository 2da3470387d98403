"""ENHSP's ``:constraint`` sections (state invariants), compiled into plain PDDL+.

ENHSP reads ``(:constraint NAME :parameters (...) :condition C)`` as a condition that
must hold in every state the plan visits, between happenings too. We compile each one
into an event that fires at the first instant at which ``C`` fails (its precondition
is ``(not C)``, so the validator and the encoder find that instant exactly) and sets a
fresh atom, and we add the negation of that atom to the goal: a plan that ever breaks
an invariant cannot reach the goal. This is at least as strict as ENHSP, which checks
invariants only at its discretisation steps. These events (``invariant`` set) are
judged after the last action of their instant, with the motion that follows it: ``v``
reaching 10 while rising keeps ``(<= (v) 10)`` when an action at that instant stops the
rise, and a durative action that ends as its over-all condition would break keeps it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from . import syntax as S
from .read_common import Context, expect_list, expect_name, keyword_fields
from .sexp import SAtom, SExpr, SList

ReadOperator = Callable[[S.Domain, str, SList, Context], S.Operator]


@dataclass(frozen=True)
class Invariant:
    """A condition that must hold in every state: ``condition`` over ``params``."""

    label: str  # how the warning names it
    base: str  # the name its event is made from
    params: SList
    condition: SExpr
    where: SList


def fresh_name(base: str, taken: set[str]) -> str:
    name, i = base, 1
    while name in taken:
        i += 1
        name = f"{base}-{i}"
    return name


def build(where: SList, *items: SExpr | str) -> SList:
    """A list node at ``where``'s position; strings become atoms."""
    return SList(tuple(_atom(i, where) if isinstance(i, str) else i for i in items), where.pos)


def read_constraint(lst: SList, ctx: Context) -> Invariant:
    """``(:constraint NAME :parameters (...) :condition C)``."""
    if len(lst.items) < 2:
        raise ctx.error("constraint without a name", lst, expected="(:constraint NAME ...)")
    name = expect_name(lst.items[1], ctx, "a constraint name")
    cctx = ctx.enter(f"constraint {name.raw}")
    fields = keyword_fields(lst, cctx, (":parameters", ":condition"))
    if ":condition" not in fields:
        raise cctx.error("constraint without :condition", lst, expected=":condition C")
    params = expect_list(fields.get(":parameters", SList((), lst.pos)), cctx, "a parameter list")
    label = f"ENHSP state invariant '{name.raw}' (:constraint)"
    return Invariant(label, name.text, params, fields[":condition"], lst)


def compile_invariants(
    domain: S.Domain, invariants: list[Invariant], ctx: Context, read_operator: ReadOperator
) -> None:
    """Add one event per invariant and the goal conjunct that forbids violations."""
    if not invariants:
        return
    flag = fresh_name("invariant-violated", set(domain.predicates))
    pos = invariants[0].where.pos
    domain.predicates[flag] = S.Signature(flag, (), pos)
    for inv in invariants:
        event = _violation_event(domain, inv, flag)
        op = read_operator(domain, "event", event, ctx)
        domain.operators.append(replace(op, invariant=True))
        if not inv.label:  # compiled from plain PDDL (over all): nothing to warn about
            continue
        ctx.warn(
            f"{inv.label} read as event '{event.items[1].raw}': a plan that breaks it "
            "cannot reach the goal",
            inv.where.pos,
        )
    domain.goal_extras.append(S.Connective("not", (S.PredRef(flag, (), pos),)))


def _violation_event(domain: S.Domain, inv: Invariant, flag: str) -> SList:
    event_name = fresh_name(f"{inv.base}-violated", {op.name for op in domain.operators})
    w = inv.where
    precondition = build(w, "and", build(w, "not", inv.condition), build(w, "not", build(w, flag)))
    return build(
        w, ":event", event_name, ":parameters", inv.params, ":precondition", precondition,
        ":effect", build(w, flag),
    )  # fmt: skip


def _atom(text: str, where: SList) -> SAtom:
    return SAtom(text.lower(), text, where.pos)
