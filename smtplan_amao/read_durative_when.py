"""Conditional effects of durative actions: ``(when <timed conditions> <timed effects>)``.

PDDL 2.1 lets a durative action's effect depend on conditions read at its start or at
its end. Each one is compiled onto the snap actions of :mod:`smtplan_amao.read_durative`:

* conditions and effects at the same end: a plain ``when`` of that snap action;
* an at-end effect under an at-start condition: a fresh atom ``A@when<k>`` of the
  action's (and the enclosing ``forall``'s) parameters remembers at the start whether
  the condition held; the end applies the effect if it did (and its at-end conditions
  hold) and clears the atom. One ground action never overlaps itself, so one atom per
  ground action is enough.

An at-start effect cannot wait for an at-end condition (an input error), and an
over-all condition or a continuous effect under ``when`` is named as unsupported.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from . import syntax as S
from .read_common import Context, expect_list, head_of, read_typed_list
from .read_constraint import build, fresh_name
from .sexp import SAtom, SExpr, SList

TIMES = (("at", "start"), ("at", "end"))


@dataclass
class TimedWhen:
    """One conditional effect, split by time; ``scopes`` are the enclosing forall lists."""

    lst: SList
    start_conds: list[SExpr] = field(default_factory=list)
    end_conds: list[SExpr] = field(default_factory=list)
    start_effects: list[SExpr] = field(default_factory=list)
    end_effects: list[SExpr] = field(default_factory=list)
    scopes: tuple[SList, ...] = ()


def read_when(lst: SList, ctx: Context) -> TimedWhen:
    if len(lst.items) != 3:
        raise ctx.error(
            "expected a conditional effect", lst, expected="(when <timed condition> <timed effect>)"
        )
    out = TimedWhen(lst)
    for item in conjuncts(lst.items[1], ctx, "a timed condition such as (at start (p))"):
        slot = _slot(item, out.start_conds, out.end_conds)
        if slot is None:
            if timed_key(item) == ("over", "all"):
                raise ctx.unsupported("an over-all condition of a conditional effect", item)
            raise ctx.error(
                "expected a timed condition", item, expected="(at start c) or (at end c)"
            )
        slot.append(item.items[2])
    for item in conjuncts(lst.items[2], ctx, "a timed effect such as (at end (p))"):
        slot = _slot(item, out.start_effects, out.end_effects)
        if slot is None:
            if head_of(item) in ("increase", "decrease") and "#t" in words(item):
                raise ctx.unsupported("continuous effect inside 'when'", item)
            raise ctx.error("expected a timed effect", item, expected="(at start e) or (at end e)")
        slot.append(item.items[2])
    if out.start_effects and out.end_conds:
        raise ctx.error(
            "an at-start effect cannot depend on an at-end condition",
            lst,
            expected="conditions at start for effects at start",
        )
    return out


def compile_whens(
    domain: S.Domain,
    name: str,
    typed: tuple[S.Param, ...],
    args: list[SAtom],
    whens: list[TimedWhen],
    ctx: Context,
) -> tuple[list[SList], list[SList]]:
    """The effects the start and the end snap actions gain."""
    start: list[SList] = []
    end: list[SList] = []
    for k, w in enumerate(whens):
        lst = w.lst
        if w.start_effects:
            start.append(_scoped(w, _when(lst, w.start_conds, w.start_effects)))
        if not w.end_effects:
            continue
        if not w.start_conds:
            end.append(_scoped(w, _when(lst, w.end_conds, w.end_effects)))
            continue
        flag = _flag(domain, name, k, typed, w, ctx)
        ref = build(lst, flag, *args, *_scope_args(w))
        start.append(_scoped(w, _when(lst, w.start_conds, [ref])))
        end.append(_scoped(w, _when(lst, [ref, *w.end_conds], w.end_effects)))
        end.append(_scoped(w, build(lst, "not", ref)))
    return start, end


def _flag(domain: S.Domain, name: str, k: int, typed: tuple[S.Param, ...], w: TimedWhen,
          ctx: Context) -> str:  # fmt: skip
    """A fresh predicate: did the start see the condition of conditional effect ``k``?"""
    params = list(typed)
    for scope in w.scopes:
        params += read_typed_list(scope.items, ctx.enter("forall"), True)
    flag = fresh_name(f"{name}@when{k}", set(domain.predicates) | set(domain.functions))
    domain.predicates[flag] = S.Signature(flag, tuple(params), w.lst.pos)
    return flag


def _when(lst: SList, conds: list[SExpr], effects: list[SExpr]) -> SList:
    if not conds:
        return build(lst, "and", *effects)
    return build(lst, "when", build(lst, "and", *conds), build(lst, "and", *effects))


def _scoped(w: TimedWhen, effect: SList) -> SList:
    for scope in reversed(w.scopes):
        effect = build(w.lst, "forall", scope, effect)
    return effect


def _scope_args(w: TimedWhen) -> list[SAtom]:
    return [a for s in w.scopes for a in s.items if isinstance(a, SAtom) and a.text.startswith("?")]


def conjuncts(node: SExpr, ctx: Context, what: str) -> list[SList]:
    lst = expect_list(node, ctx, what)
    if not lst.items:
        return []
    if head_of(lst) != "and":
        return [lst]
    return [part for item in lst.items[1:] for part in conjuncts(item, ctx, what)]


def timed_slot(lst: SList, slots: dict[tuple[str, str], list]) -> list | None:
    """The list of ``slots`` that a timed item such as ``(at start x)`` goes to."""
    key = timed_key(lst)
    return None if key is None else slots.get(key)


def _slot(lst: SList, start: list[SExpr], end: list[SExpr]) -> list[SExpr] | None:
    return timed_slot(lst, {TIMES[0]: start, TIMES[1]: end})


def timed_key(lst: SList) -> tuple[str, str] | None:
    if len(lst.items) != 3 or not all(isinstance(i, SAtom) for i in lst.items[:2]):
        return None
    return (lst.items[0].text, lst.items[1].text)


def words(node: SExpr) -> set[str]:
    if isinstance(node, SAtom):
        return {node.text}
    return {w for item in node.items for w in words(item)}
