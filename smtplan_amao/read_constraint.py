"""ENHSP's ``:constraint`` sections (state invariants), compiled into plain PDDL+.

ENHSP reads ``(:constraint NAME :parameters (...) :condition C)`` as a condition that
must hold in every state the plan visits, between happenings too. We compile each one
into an event that fires at the first instant at which ``C`` fails (its precondition
is ``(not C)``, so the validator and the encoder find that instant exactly) and sets a
fresh atom, and we add the negation of that atom to the goal: a plan that ever breaks
an invariant cannot reach the goal. This is at least as strict as ENHSP, which checks
invariants only at its discretisation steps; the one difference is at a boundary that
a flow touches while it crosses it (``(<= (v) 10)`` with ``v`` reaching 10 and
rising): the event fires there even when an action at that same instant stops the
rise, since flow-triggered events come before the actions of their instant.
"""

from __future__ import annotations

from collections.abc import Callable

from . import syntax as S
from .read_common import Context, expect_list, expect_name, keyword_fields
from .sexp import SAtom, SExpr, SList

ReadOperator = Callable[[S.Domain, str, SList, Context], S.Operator]


def fresh_name(base: str, taken: set[str]) -> str:
    name, i = base, 1
    while name in taken:
        i += 1
        name = f"{base}-{i}"
    return name


def compile_constraints(
    domain: S.Domain, pending: list[SList], ctx: Context, read_operator: ReadOperator
) -> None:
    """Add one event per constraint and the goal conjunct that forbids violations."""
    if not pending:
        return
    flag = fresh_name("invariant-violated", set(domain.predicates))
    pos = pending[0].pos
    domain.predicates[flag] = S.Signature(flag, (), pos)
    for lst in pending:
        event = _violation_event(domain, lst, flag, ctx)
        domain.operators.append(read_operator(domain, "event", event, ctx))
        ctx.warn(
            f"ENHSP state invariant '{lst.items[1].raw}' (:constraint) read as event "
            f"'{event.items[1].raw}': a plan that breaks it cannot reach the goal",
            lst.pos,
        )
    domain.goal_extras.append(S.Connective("not", (S.PredRef(flag, (), pos),)))


def _violation_event(domain: S.Domain, lst: SList, flag: str, ctx: Context) -> SList:
    if len(lst.items) < 2:
        raise ctx.error("constraint without a name", lst, expected="(:constraint NAME ...)")
    name = expect_name(lst.items[1], ctx, "a constraint name")
    cctx = ctx.enter(f"constraint {name.raw}")
    fields = keyword_fields(lst, cctx, (":parameters", ":condition"))
    if ":condition" not in fields:
        raise cctx.error("constraint without :condition", lst, expected=":condition C")
    params = fields.get(":parameters", SList((), lst.pos))
    expect_list(params, cctx, "a parameter list")
    taken = {op.name for op in domain.operators}
    event_name = fresh_name(f"{name.text}-violated", taken)

    def node(*items: SExpr | str) -> SList:
        return SList(tuple(_atom(i, lst) if isinstance(i, str) else i for i in items), lst.pos)

    never = node("not", node(flag))
    precondition = node("and", node("not", fields[":condition"]), never)
    return node(
        ":event", event_name, ":parameters", params, ":precondition", precondition,
        ":effect", node(flag),
    )  # fmt: skip


def _atom(text: str, where: SList) -> SAtom:
    return SAtom(text.lower(), text, where.pos)
