"""The variables of one happening and the constraints that order happenings in time.

``t_{i-1} <= t_i`` (or ``<`` without shared time points); symmetry breaking (a
happening other than the last does something; two happenings share an instant only if
the first one's slots are all used); and, with ``min_separation`` s > 0, happenings with
actions at least s apart. Each function returns the terms to assert.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .backend_registry import Backend
from .encode_terms import SymState
from .encoding_config import EncodingConfig

Term = Any


@dataclass
class HappeningVars:
    time: Term
    state_in: SymState
    index: int = 0
    state_out: SymState | None = None
    acts: dict[str, Term] = field(default_factory=dict)
    slots: list[list[tuple[str, Term]]] = field(default_factory=list)  # (action, do-var)
    fired: list[tuple[str, Term]] = field(default_factory=list)  # (event, fire-var)
    end: Term | None = None  # the assumption literal "this is the last happening"
    busy: Term | None = None  # an action, a flow-triggered event or a process switch here
    full: Term | None = None  # the last action slot is used
    acting: Term | None = None  # some action slot is used
    last_acting_time: Term | None = None  # time of the latest happening <= this with actions
    acted: Term | None = None  # some happening <= this has actions


def order_after(config: EncodingConfig, b: Backend, prev: HappeningVars, time: Term) -> list[Term]:
    """A new happening at ``time`` after ``prev``."""
    terms = [b.cmp("<=" if config.shared_time_points else "<", prev.time, time)]
    if config.slot_symmetry:
        if prev.busy is not None and prev.index >= 1:  # happening 0 may be idle
            terms.append(prev.busy)
        if config.shared_time_points and prev.full is not None:
            terms.append(b.implies(b.cmp("=", time, prev.time), prev.full))
    return terms


def separate(
    config: EncodingConfig, b: Backend, prev: HappeningVars | None, hv: HappeningVars
) -> list[Term]:
    """With ``min_separation`` s > 0, two happenings with actions are at least s apart
    (PDDL 2.1 and VAL want mutex actions an epsilon apart); happenings of events only are
    not constrained, as they are not in the plan."""
    gap = config.separation
    if gap == 0 or hv.acting is None:
        return []
    if prev is None:
        hv.last_acting_time, hv.acted = hv.time, hv.acting
        return []
    since = b.add([hv.time, b.mul([b.num(-1), prev.last_acting_time])])
    far = b.implies(b.and_([hv.acting, prev.acted]), b.cmp(">=", since, b.num(gap)))
    hv.last_acting_time = b.ite(hv.acting, hv.time, prev.last_acting_time)
    hv.acted = b.or_([hv.acting, prev.acted])
    return [far]
