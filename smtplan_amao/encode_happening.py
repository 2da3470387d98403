"""The happening-bounded encoding, built layer by layer for incremental deepening.

Happening ``i`` (time ``t_i``, ``t_0 = 0 <= t_1 <= ...``) is a chain of symbolic states,
exactly the validator's order: the state reached by the flow, a cascade of forced
events, then per action slot an optional action followed by a cascade. Its last state
``out_i`` starts interval ``i``, on which process ``p`` is active (``act_i[p]``) iff its
precondition holds just after ``t_i`` (right limits under the interval's own flow). The
values at ``t_{i+1}`` are the closed-form trajectories (:mod:`encode_flows`) at
``d_i = t_{i+1} - t_i``; zero-crossing constraints keep every relevant comparison from
changing sign strictly inside the interval. The goal is asked of ``out_n`` under the
assumption literal ``end_n``. See ``encodings/README.md`` for the switches.
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Any

from . import ir
from .backend_registry import Backend
from .encode_activity import from_exact
from .encode_cascade import cascade, unique
from .encode_cone import cond_vars, cone_of_influence, effect_writes, reads
from .encode_effects import apply_guarded
from .encode_flows import act_symbol, check_polynomial, polynomial_part, vector_field
from .encode_merge import merge_processes
from .encode_order import HappeningVars, order_after, separate
from .encode_terms import Conditions, Motion, SymState, smt_name
from .encode_wait import empty_run, waiting_points, waiting_start
from .encode_zero import ZeroCrossing
from .encoding_config import EncodingConfig
from .evaluate import State, compares_in
from .simplify import conjuncts
from .still import fold_still
from .trace import ValidationReport

Term = Any


class HappeningEncoder:
    def __init__(
        self,
        task: ir.Task,
        config: EncodingConfig,
        backend: Backend,
        also: frozenset[str] = frozenset(),
        waits: list[tuple[Fraction, State]] | None = None,
        empty: ValidationReport | None = None,
    ) -> None:
        self.original = task  # ``also``: fluents to keep beyond the goal's cone (a metric)
        self.task = fold_still(task) if config.fold_still else task
        if config.cone_of_influence:
            self.task = cone_of_influence(self.task, also)
        self.config, self.b = config, backend
        self.conds = Conditions(backend, dict(self.task.static_values))
        # processes whose flow has no polynomial closed form: forced inactive everywhere
        self.frozen: frozenset[str] = frozenset()
        if config.non_polynomial == "inactive":
            self.task, frozen = polynomial_part(self.task)
            self.frozen = frozenset(act_symbol(p) for p, _ in frozen)
        if config.merge_processes:  # the frozen ones stay apart, under their own names
            apart = frozenset(p.name for p in self.task.processes if act_symbol(p) in self.frozen)
            self.task = merge_processes(self.task, apart)
        check_polynomial(self.task.processes)
        self.field = vector_field(self.task.processes)
        self.zero = ZeroCrossing(self, self.task, self.field, config)
        self.happenings: list[HappeningVars] = []
        # the empty plan's happenings, where happening 0 may start (``wait_points``); an
        # encoder built again for the same task is given those of the first one
        began = time.perf_counter()
        if waits is None:  # the empty plan's run also starts the plans' validations
            empty = empty_run(task, config.wait_points, budget_s=config.wait_budget_s)
            waits = waiting_points(task, config.wait_points, empty)
        self.waits, self.empty = waits, empty
        self.wait_s = time.perf_counter() - began
        self.constraints: list[Term] = []
        self.readers = self._readers()
        writes = set().union(*(effect_writes(a.effects) for a in self.task.actions))
        self.event_writes = set().union(*(effect_writes(e.effects) for e in self.task.events))
        # processes with Boolean effects (the paper's Original flags), what they write and
        # the events that read it: the same in every cascade, computed once
        self.effectful = [p for p in self.task.processes if p.effects]
        self.process_writes = set().union(*(effect_writes(p.effects) for p in self.effectful))
        self.process_readers = [
            e for v in sorted(self.process_writes) for e in self.readers.get(v, [])
        ]
        # flags that processes set and process preconditions read: activities must be
        # settled again after those effects (``settle_rounds``); 0 rounds: never
        self.steering = any(
            cond_vars(p.precondition) & self.process_writes for p in self.task.processes
        )
        self.feedback = config.settle_rounds > 0 and self.steering
        # invariants are judged once per happening, after its last slot (the validator:
        # after the last action of the instant, with the motion that follows it)
        self.invariants = [e for e in self.task.events if e.invariant]
        self.plain_events = [e for e in self.task.events if not e.invariant]
        # after an action: readers of what actions write, and every event whose right
        # limit depends on the motion (an action may start or stop processes)
        self.moved = [e for e in self.task.events if self.motion_dependent(e.precondition)]
        readers = [e for v in sorted(writes) for e in self.readers.get(v, [])]
        self.after_action = [e for e in unique(readers + self.moved) if not e.invariant]
        self.derivs: dict = {}
        # every settling encoded without the rounds from the exact truth, to add them later
        self.settlings: list[tuple[dict[str, Term], SymState, list[ir.GroundProcess]]] = []

    # -- bookkeeping ------------------------------------------------------------
    def require(self, term: Term) -> None:
        self.constraints.append(term)
        self.b.constrain(term)

    def fresh(self, prefix: str) -> Any:
        def make(name: str, expr: Term) -> Term:
            is_num = name in self.task.fluents or name in self.task.init_values
            var = (self.b.real if is_num else self.b.boolean)(smt_name(prefix, name))
            self.require(self.b.iff(var, expr))
            return var

        return make

    def _readers(self) -> dict[str, list[ir.GroundEvent]]:
        out: dict[str, list[ir.GroundEvent]] = {}
        for ev in self.task.events:
            for var in sorted(reads(ev) | self._motion_reads(ev.precondition)):
                out.setdefault(var, []).append(ev)
        return out

    def motion_dependent(self, cond: ir.Condition) -> bool:
        return any(c.expr.variables() & set(self.field) for c in compares_in(cond))

    def _motion_reads(self, cond: ir.Condition) -> set[str]:
        return {v for f in cond_vars(cond) if f in self.field for v in self.field[f].variables()}

    def initial_state(self) -> SymState:
        b, t = self.b, self.task
        values: dict[str, Term] = {a: (b.true if a in t.init_true else b.false) for a in t.atoms}
        for f in t.fluents:
            if f in t.init_values:
                values[f] = b.num(t.init_values[f])
            else:  # undefined until assigned: any value; the validator rejects a plan
                values[f] = b.real(smt_name("undefined", f))  # that reads it before
        return SymState(values)

    # -- happenings ---------------------------------------------------------------
    def extend(self) -> int:
        """Add the next happening (and the interval before it); return its index."""
        i = len(self.happenings)
        if i == 0:
            start = waiting_start(self.b, self.task, self.initial_state(), self.waits, self.require)
            hv = HappeningVars(*start)
        else:
            prev = self.happenings[i - 1]
            time = self.b.real(smt_name("t", i))
            for term in order_after(self.config, self.b, prev, time):
                self.require(term)
            hv = HappeningVars(time, self.zero.interval(i - 1, prev, time), i)
        self.happenings.append(hv)
        self._encode_happening(i, hv)
        prev = self.happenings[i - 1] if i > 0 else None
        for term in separate(self.config, self.b, prev, hv):
            self.require(term)
        return i

    def _encode_happening(self, i: int, hv: HappeningVars) -> None:
        b, procs = self.b, self.task.processes
        hv.acts = {act_symbol(p): b.boolean(smt_name("act", i, p.name)) for p in procs}
        depth = self.config.max_taylor_degree
        pre = self._acts_before(i, hv)
        before = Motion(self.field, pre, self.derivs, depth)
        state = cascade(self, i, "c0", hv.state_in, before, self.plain_events, hv)
        signals = [v for _, v in hv.fired]
        if i > 0:
            prev = self.happenings[i - 1].acts
            signals += [
                b.not_(b.iff(pre[k], prev[k])) for k in sorted(pre) if pre[k] is not prev[k]
            ]
        motion = Motion(self.field, hv.acts, self.derivs, depth)  # the outgoing interval's
        previous_used: Term | None = None
        useds: list[Term] = []
        for k in range(self.config.actions_per_happening):
            state, used = self._slot(i, k, state, hv)
            signals.append(used)
            useds.append(used)
            hv.full = used
            if self.config.slot_symmetry and previous_used is not None:
                self.require(b.implies(used, previous_used))
            previous_used = used
            last = k == self.config.actions_per_happening - 1
            if self.config.cascade_between_actions or last:
                outgoing = hv.acts if last else None
                settled = self.settled_motion(f"set.{i}.{k}", state, outgoing)
                events = unique(self.after_action + self.invariants) if last else self.after_action
                state = cascade(self, i, f"c{k + 1}", state, settled, events, hv)
        hv.state_out = state
        hv.busy = b.or_(signals)
        hv.acting = b.or_(useds)
        self.define_acts(hv.acts, state, motion)

    def _acts_before(self, i: int, hv: HappeningVars) -> dict[str, Term]:
        """Activities settled at the state reached by the flow (before events and actions).

        A process without numeric conditions keeps the activity of the interval before
        (the flow changes no atom); the others get their own right-limit definition.
        """
        acts: dict[str, Term] = {}
        fresh = []
        for proc in self.task.processes:
            sym = act_symbol(proc)
            if i > 0 and not compares_in(proc.precondition):
                acts[sym] = self.happenings[i - 1].acts[sym]
            else:
                acts[sym] = self.b.boolean(smt_name("pre", i, proc.name))
                fresh.append(proc)
        motion = Motion(self.field, acts, self.derivs, self.config.max_taylor_degree)
        self.define_acts(acts, hv.state_in, motion, fresh)
        return acts

    def settled_motion(
        self, prefix: str, state: SymState, outgoing: dict[str, Term] | None
    ) -> Motion:
        """The activities settled at ``state`` (right after an action), as the validator
        settles them before the events of a cascade level. A process without numeric
        conditions is active iff its precondition holds (after the last slot: the outgoing
        activity itself when no event writes what it reads); the others get a variable
        with the right-limit definition."""
        acts: dict[str, Term] = {}
        fresh = []
        for proc in self.task.processes:
            if outgoing is not None and not compares_in(proc.precondition):
                if not cond_vars(proc.precondition) & self.event_writes:
                    acts[act_symbol(proc)] = outgoing[act_symbol(proc)]
                    continue
            if compares_in(proc.precondition):
                acts[act_symbol(proc)] = self.b.boolean(smt_name(prefix, proc.name))
                fresh.append(proc)
            else:
                acts[act_symbol(proc)] = self.conds.holds(proc.precondition, state)
        motion = Motion(self.field, acts, self.derivs, self.config.max_taylor_degree)
        self.define_acts(acts, state, motion, fresh)
        return motion

    def define_acts(
        self,
        acts: dict[str, Term],
        state: SymState,
        motion: Motion,
        procs: list[ir.GroundProcess] | None = None,
    ) -> None:
        """``act_p`` iff the precondition of ``p`` holds just after now, under ``motion``.

        The validator settles activities from the exact truth: with ``activity_rounds``
        the activities are also those its rounds reach from there (``encode_activity``).
        Without: no self-support, a comparison of the precondition's top-level
        conjunction that is false now must become true under the motion of the *other*
        processes (gravity at exactly its strict threshold 180 stays off unless something
        else moves)."""
        procs = list(self.task.processes) if procs is None else procs
        if self.frozen:
            for sym in sorted(self.frozen & set(acts)):
                self.require(self.b.not_(acts[sym]))
        reached = from_exact(self, acts, state, procs)
        if reached is None and self.config.rounds_on_rejection:  # kept to add them later
            self.settlings.append((acts, state, procs))
        for proc in procs:
            sym = act_symbol(proc)
            right = self.conds.holds(proc.precondition, state, motion)
            self.require(self.b.iff(acts[sym], right))
            if reached is not None:
                self.require(self.b.iff(acts[sym], reached[sym]))
                continue
            own = self._own_comparisons(proc)
            if own:
                others = motion.without(sym)
                for cmp in own:
                    support = self.b.or_(
                        [self.conds.holds(cmp, state), self.conds.holds(cmp, state, others)]
                    )
                    self.require(self.b.implies(acts[sym], support))

    def _own_comparisons(self, proc: ir.GroundProcess) -> list[ir.Compare]:
        """Top-level comparisons of the precondition over fluents the process itself moves."""
        moved = {r.fluent for r in proc.rates}
        items = conjuncts(proc.precondition)
        return [c for c in items if isinstance(c, ir.Compare) and c.expr.variables() & moved]

    def _slot(self, i: int, k: int, state: SymState, hv: HappeningVars) -> tuple[SymState, Term]:
        b = self.b
        dos = [(a.name, b.boolean(smt_name("do", i, k, a.name))) for a in self.task.actions]
        hv.slots.append(dos)
        seen: Term = b.false
        for n, (_, var) in enumerate(dos):  # at most one action per slot (ladder)
            if n:
                self.require(b.implies(var, b.not_(seen)))
            seen = b.or_([seen, var]) if n else var
        for action, (_, var) in zip(self.task.actions, dos, strict=True):
            self.require(b.implies(var, self.conds.holds(action.precondition, state)))
        guarded = [(var, a.effects) for a, (_, var) in zip(self.task.actions, dos, strict=True)]
        side: list[Term] = []
        new = apply_guarded(self.conds, guarded, state, self.fresh(f"h{i}.a{k}"), side)
        for term in side:
            self.require(term)
        return new, b.or_([v for _, v in dos])

    # -- goal ---------------------------------------------------------------------
    def end_literal(self, n: int) -> Term:
        """A literal that, assumed, makes happening ``n`` the last one and asks the goal."""
        hv = self.happenings[n]
        if hv.end is None:
            hv.end = self.b.boolean(smt_name("end", n))
            assert hv.state_out is not None
            self.require(self.b.implies(hv.end, self.conds.holds(self.task.goal, hv.state_out)))
        return hv.end
