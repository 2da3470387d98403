"""The ground intermediate representation (IR) that every back end reads.

Syntax lives in :mod:`smtplan_amao.syntax`; this module is the grounded, simplified,
semantics-ready form: Boolean atoms and numeric fluents are named by strings such as
``"(connected l1 l2)"`` and ``"(angle l1 v)"``, numeric expressions are exact
:class:`~smtplan_amao.poly.Poly` objects over fluent names, and every comparison is
normalised to ``poly OP 0``.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal

from .errors import Position
from .poly import Poly

CompareOp = Literal["<", "<=", "=", ">=", ">", "!="]
NumericOp = Literal["assign", "increase", "decrease", "scale-up", "scale-down"]


# -- conditions ---------------------------------------------------------------
@dataclass(frozen=True)
class Truth:
    """The constant condition ``true`` or ``false``."""

    value: bool


@dataclass(frozen=True)
class Atom:
    """A ground Boolean fluent, true when present in the state."""

    name: str


@dataclass(frozen=True)
class Compare:
    """``expr OP 0`` for an exact polynomial over numeric fluents."""

    op: CompareOp
    expr: Poly


@dataclass(frozen=True)
class Not:
    item: Condition


@dataclass(frozen=True)
class And:
    items: tuple[Condition, ...]


@dataclass(frozen=True)
class Or:
    items: tuple[Condition, ...]


Condition = Truth | Atom | Compare | Not | And | Or
TRUE = Truth(True)
FALSE = Truth(False)


# -- effects ------------------------------------------------------------------
@dataclass(frozen=True)
class BoolEffect:
    """Add (``value=True``) or delete (``value=False``) a Boolean atom."""

    atom: str
    value: bool


@dataclass(frozen=True)
class NumericEffect:
    """A discrete numeric update, evaluated in the state before the happening."""

    fluent: str
    op: NumericOp
    expr: Poly


@dataclass(frozen=True)
class ConditionalEffect:
    """``(when cond effects)``: the effects apply if ``cond`` holds before."""

    condition: Condition
    effects: tuple[Effect, ...]


Effect = BoolEffect | NumericEffect | ConditionalEffect


@dataclass(frozen=True)
class RateTerm:
    """``d fluent / dt += rate`` while the owning process is active."""

    fluent: str
    rate: Poly
    pos: Position | None = field(default=None, compare=False)  # the continuous effect


# -- ground operators ---------------------------------------------------------
@dataclass(frozen=True)
class GroundAction:
    """An instantaneous action (also used for events: same shape)."""

    name: str  # e.g. "(start-increase l1 l2 v)"
    precondition: Condition
    effects: tuple[Effect, ...]


@dataclass(frozen=True)
class GroundEvent:
    name: str
    precondition: Condition
    effects: tuple[Effect, ...]
    # compiled from an invariant (over all, :constraint): judged with the motion that
    # follows the actions of its instant, not before them (validate.py)
    invariant: bool = False


@dataclass(frozen=True)
class GroundProcess:
    """A process: while ``precondition`` holds, every rate term is active.

    ``effects`` holds discrete (Boolean) effects a process may carry, as the paper's
    Original formulation does; they take effect when the process is active.
    """

    name: str
    precondition: Condition
    rates: tuple[RateTerm, ...]
    effects: tuple[Effect, ...] = ()


@dataclass(frozen=True)
class Metric:
    direction: Literal["minimize", "maximize"]
    expr: Poly | None  # None when the metric is only total-time
    text: str  # the metric as written, for reports


FlowKind = Literal["none", "constant", "linear", "polynomial"]


@dataclass
class Task:
    """A ground PDDL+ problem: initial state, operators, goal."""

    domain_name: str
    problem_name: str
    requirements: tuple[str, ...]
    atoms: tuple[str, ...]  # every Boolean fluent that can change
    fluents: tuple[str, ...]  # every numeric fluent that can change
    init_true: frozenset[str]
    init_values: dict[str, Fraction]
    actions: tuple[GroundAction, ...]
    processes: tuple[GroundProcess, ...]
    events: tuple[GroundEvent, ...]
    goal: Condition
    metric: Metric | None = None
    static_true: frozenset[str] = field(default_factory=frozenset)
    static_values: dict[str, Fraction] = field(default_factory=dict)

    def action(self, name: str) -> GroundAction | None:
        """Look up a ground action by its canonical name, e.g. ``(stop l1 l2 v)``: as
        spelt, else in any case when that is unambiguous (names are folded unless the
        domain declares names that differ only in case)."""
        exact, folded = self._actions_by_name()
        return exact.get(name) or folded.get(name.lower())

    def _actions_by_name(self) -> tuple[dict[str, GroundAction], dict[str, GroundAction]]:
        cache = self.__dict__.get("_action_index")
        if cache is None:
            exact = {a.name: a for a in self.actions}
            spellings = Counter(a.name.lower() for a in self.actions)
            folded = {a.name.lower(): a for a in self.actions if spellings[a.name.lower()] == 1}
            cache = self.__dict__["_action_index"] = (exact, folded)
        return cache

    def motion_is_linear(self) -> bool:
        """Is every motion linear in time (constant rates, or none)? Then the encoding's
        formulas are linear; chained flows (MCUA) make them nonlinear real arithmetic."""
        return self.flow_kind() in ("none", "constant")

    def flow_kind(self) -> FlowKind:
        """How hard the continuous dynamics are.

        constant: every rate is a number (motion is linear in time); linear: rates
        are linear expressions over fluents (chained flows such as speed' = a,
        x' = speed give motion polynomial in time); polynomial: some rate is
        nonlinear in the fluents.
        """
        rates = [r.rate for p in self.processes for r in p.rates]
        if not rates:
            return "none"
        if all(r.is_constant() for r in rates):
            return "constant"
        if all(r.is_linear() for r in rates):
            return "linear"
        return "polynomial"
