"""Process activity as the validator settles it: rounds from the exact truth.

The encoding's activities are a fixpoint of "the precondition holds just after now under
the motion they induce"; the validator (``simstep.settle``) starts from the exact truth
of the preconditions and takes rounds of right limits until nothing changes, so a
self-sustaining activation (two processes carrying each other across a strict
threshold) is a fixpoint it never reaches. With ``activity_rounds = R`` the encoding
computes ``R`` such rounds (terms, no new variables) and equates them with its fixpoint.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

from . import ir
from .encode_flows import act_symbol
from .encode_terms import Motion, SymState

if TYPE_CHECKING:
    from .encode_happening import HappeningEncoder

Term = Any


def from_exact(
    enc: HappeningEncoder, acts: dict[str, Term], state: SymState, procs: list[ir.GroundProcess]
) -> dict[str, Term] | None:
    """The activities of ``procs`` after ``activity_rounds`` rounds: first the
    preconditions' exact truth, then each round their right limits under the motion of
    the round before. None when the switch is off or no precondition of ``procs`` can
    depend on the motion (then the rounds change nothing)."""
    rounds = enc.config.activity_rounds
    if rounds == 0 or not any(enc.motion_dependent(p.precondition) for p in procs):
        return None
    reached = dict(acts)
    for proc in procs:
        reached[act_symbol(proc)] = enc.conds.holds(proc.precondition, state)
    for _ in range(rounds):
        motion = Motion(enc.field, reached, enc.derivs, enc.config.max_taylor_degree)
        step = {act_symbol(p): enc.conds.holds(p.precondition, state, motion) for p in procs}
        reached = {**reached, **step}
    return reached


def settle_from_exact(enc: HappeningEncoder, rounds: int) -> bool:
    """Switch ``activity_rounds`` on now: for every settling encoded so far (an
    incremental solver only gains constraints, so the bounds it refuted stay refuted)
    and every one to come. False when it is on already or ``rounds`` is 0."""
    if enc.config.activity_rounds or not rounds:
        return False
    enc.config = replace(enc.config, activity_rounds=rounds)
    for acts, state, procs in enc.settlings:
        reached = from_exact(enc, acts, state, procs)
        if reached is None:  # no precondition there depends on the motion
            continue
        for proc in procs:
            sym = act_symbol(proc)
            enc.require(enc.b.iff(acts[sym], reached[sym]))
    enc.settlings.clear()
    return True
