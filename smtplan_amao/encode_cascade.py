"""Event cascades of a happening: forced levels of events, livelock and fixpoint checks.

A level fires every candidate event enabled at its state (exactly now or just after,
under the settled motion), all together. The Boolean effects of the processes that run
hold just after the instant: an event reads them in its right limit only, and the state
after the cascade carries them into the interval; an event whose effect a process undoes
and that is enabled again just after now is a livelock. See ``encodings/README.md``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from . import ir
from .encode_cone import cond_vars, effect_writes
from .encode_effects import apply_guarded
from .encode_flows import act_symbol
from .encode_terms import Motion, SymState, smt_name

if TYPE_CHECKING:
    from .encode_happening import HappeningEncoder
    from .encode_order import HappeningVars

Term = Any


def cascade(
    enc: HappeningEncoder,
    i: int,
    tag: str,
    state: SymState,
    motion: Motion,
    candidates: list[ir.GroundEvent],
    hv: HappeningVars,
) -> SymState:
    b = enc.b
    # the state just after now: with the Boolean effects of the processes that run
    right, motion = effects_fixpoint(enc, f"h{i}.{tag}.p", state, motion)
    proc_readers = enc.process_readers
    candidates = unique([*candidates, *proc_readers])
    for level in range(enc.config.cascade_depth):
        if not candidates:
            return right
        fires = [(e, b.boolean(smt_name("fire", i, tag, level, e.name))) for e in candidates]
        for ev, var in fires:
            enc.require(b.iff(var, enabled(enc, ev.precondition, state, right, motion)))
        hv.fired.extend((ev.name, var) for ev, var in fires)
        side: list[Term] = []
        guarded = [(var, ev.effects) for ev, var in fires]
        new = apply_guarded(enc.conds, guarded, state, enc.fresh(f"h{i}.{tag}.{level}"), side)
        for term in side:
            enc.require(term)
        # the validator settles the activities again before each level and reads the
        # Boolean effects of the running processes just after now: an event whose
        # effect a process undoes, enabled again there, is a livelock
        written = set().union(*(effect_writes(ev.effects) for ev in candidates))
        prefix = f"set.{i}.{tag}.{level}"
        if enc.feedback:  # flags steer the motion: settle everything again, as the validator
            motion = enc.settled_motion(prefix, new, None)
        else:
            motion = resettle_effectful(enc, prefix, new, motion, written)
        after, motion = effects_fixpoint(enc, f"h{i}.{tag}.p{level}", new, motion)
        for ev, var in fires:  # livelock: still enabled right after firing
            still = enabled(enc, ev.precondition, new, after, motion)
            enc.require(b.implies(var, b.not_(still)))
        readers = [e for v in sorted(written) for e in enc.readers.get(v, [])]
        moved = enc.moved if enc.feedback else []  # the re-settled motion may start any
        candidates = unique([*readers, *proc_readers, *moved] if readers else [])
        state, right = new, after
    for ev in candidates:  # the fixpoint is reached within the depth
        enc.require(b.not_(enabled(enc, ev.precondition, state, right, motion)))
    return right


def enabled(
    enc: HappeningEncoder, cond: ir.Condition, now: SymState, right: SymState, motion: Motion
) -> Term:
    """An event's precondition at an instant: exactly on ``now``, or just after it on
    ``right`` (``now`` with the Boolean effects of the running processes) under
    ``motion``; the validator's reading (``simstep.enabled_across``)."""
    if right is now or not cond_vars(cond) & enc.process_writes:  # the flags unread:
        return enc.conds.enabled(cond, now, motion)  # the usual reading (memoised)
    return enc.b.or_([enc.conds.holds(cond, now), enc.conds.holds(cond, right, motion)])


def resettle_effectful(
    enc: HappeningEncoder, prefix: str, state: SymState, motion: Motion, written: set[str]
) -> Motion:
    """``motion`` with fresh activities, defined at ``state``, for the processes with
    Boolean effects whose precondition reads what the last cascade level may have
    written (e.g. gravity setting its flag again at 0 after a wrap to 0)."""
    procs = [p for p in enc.effectful if cond_vars(p.precondition) & written]
    if not procs:
        return motion
    acts = dict(motion.acts)
    for proc in procs:
        acts[act_symbol(proc)] = enc.b.boolean(smt_name(prefix, proc.name))
    settled = Motion(enc.field, acts, enc.derivs, enc.config.max_taylor_degree)
    enc.define_acts(acts, state, settled, procs)
    return settled


def effects_fixpoint(
    enc: HappeningEncoder, prefix: str, state: SymState, motion: Motion
) -> tuple[SymState, Motion]:
    """The validator's loop before each cascade level: apply the Boolean effects of the
    active processes and, where those effects steer activities (a gravity flag that
    starts the propagation to downstream links), settle every activity again and repeat;
    after ``settle_rounds`` rounds the effects must change nothing more (the fixpoint)."""
    state = process_effects(enc, prefix, state, motion)
    if not enc.feedback:
        return state, motion
    for r in range(enc.config.settle_rounds):
        motion = enc.settled_motion(f"{prefix}.s{r}", state, None)
        new = process_effects(enc, f"{prefix}.{r}", state, motion)
        if r == enc.config.settle_rounds - 1:
            for atom in sorted(enc.process_writes):
                enc.require(enc.b.iff(new.values[atom], state.values[atom]))
        state = new
    return state, motion


def process_effects(
    enc: HappeningEncoder, prefix: str, state: SymState, motion: Motion
) -> SymState:
    """The Boolean effects of the active processes (the paper's Original flags)."""
    if not enc.effectful:
        return state
    guarded = [(motion.acts[act_symbol(p)], p.effects) for p in enc.effectful]
    side: list[Term] = []
    new = apply_guarded(enc.conds, guarded, state, enc.fresh(prefix), side)
    for term in side:
        enc.require(term)
    return new


def unique(events: list[ir.GroundEvent]) -> list[ir.GroundEvent]:
    seen: dict[str, ir.GroundEvent] = {}
    for ev in events:
        seen.setdefault(ev.name, ev)
    return list(seen.values())
