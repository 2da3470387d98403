"""Lifted PDDL+ syntax: what the readers build and the grounder consumes.

Kept apart from semantics: nothing here evaluates anything. Every node that can be the
subject of an error message carries its source position.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal

from .errors import Position

Term = str  # a variable ("?x") or an object/constant name


@dataclass(frozen=True)
class Param:
    name: str
    types: tuple[str, ...]  # more than one for (either t1 t2)
    pos: Position


# -- numeric expressions ------------------------------------------------------
@dataclass(frozen=True)
class Num:
    value: Fraction


@dataclass(frozen=True)
class FluentRef:
    name: str
    args: tuple[Term, ...]
    pos: Position


@dataclass(frozen=True)
class TimeRef:
    """The continuous-time variable ``#t``."""

    pos: Position


@dataclass(frozen=True)
class BinOp:
    op: Literal["+", "-", "*", "/"]
    args: tuple[NumExpr, ...]
    pos: Position


@dataclass(frozen=True)
class Neg:
    arg: NumExpr


@dataclass(frozen=True)
class MathCall:
    """``(abs e)``, ``(min a b ...)``, ``(sqrt e)``, ...: other dialects' functions; the
    grounder folds them when their arguments are constant, and refuses them otherwise."""

    name: str
    args: tuple[NumExpr, ...]
    pos: Position


NumExpr = Num | FluentRef | TimeRef | BinOp | Neg | MathCall


# -- conditions ---------------------------------------------------------------
@dataclass(frozen=True)
class PredRef:
    name: str
    args: tuple[Term, ...]
    pos: Position


@dataclass(frozen=True)
class Comparison:
    op: Literal["<", "<=", "=", ">=", ">"]
    left: NumExpr
    right: NumExpr
    pos: Position


@dataclass(frozen=True)
class Equality:
    """Object equality ``(= ?x ?y)``."""

    left: Term
    right: Term


@dataclass(frozen=True)
class Connective:
    op: Literal["and", "or", "not", "imply"]
    args: tuple[Formula, ...]


@dataclass(frozen=True)
class Quantified:
    quantifier: Literal["forall", "exists"]
    params: tuple[Param, ...]
    body: Formula


@dataclass(frozen=True)
class Constant:
    value: bool


Formula = PredRef | Comparison | Equality | Connective | Quantified | Constant


# -- effects ------------------------------------------------------------------
@dataclass(frozen=True)
class Literal_:
    atom: PredRef
    positive: bool


@dataclass(frozen=True)
class Assignment:
    """A discrete numeric effect."""

    op: Literal["assign", "increase", "decrease", "scale-up", "scale-down"]
    fluent: FluentRef
    expr: NumExpr
    pos: Position


@dataclass(frozen=True)
class ContinuousEffect:
    """``(increase f (* #t rate))``: f' += sign * rate while the process runs."""

    fluent: FluentRef
    rate: NumExpr
    sign: int
    pos: Position


@dataclass(frozen=True)
class When:
    condition: Formula
    effects: tuple[EffectItem, ...]


@dataclass(frozen=True)
class ForallEffect:
    params: tuple[Param, ...]
    effects: tuple[EffectItem, ...]


EffectItem = Literal_ | Assignment | ContinuousEffect | When | ForallEffect


# -- declarations -------------------------------------------------------------
@dataclass(frozen=True)
class Signature:
    name: str
    params: tuple[Param, ...]
    pos: Position


@dataclass
class Operator:
    kind: Literal["action", "process", "event"]
    name: str
    params: tuple[Param, ...]
    precondition: Formula
    effects: tuple[EffectItem, ...]
    pos: Position
    invariant: bool = False  # an event compiled from an over-all condition or :constraint


@dataclass(frozen=True)
class Derived:
    """A derived predicate ``(:derived (p ?x) body)``: ``(p a)`` holds iff ``body[a/?x]``."""

    name: str
    params: tuple[Param, ...]
    body: Formula
    pos: Position


@dataclass
class Domain:
    name: str
    filename: str
    requirements: tuple[str, ...] = ()
    types: dict[str, tuple[str, ...]] = field(default_factory=dict)  # type -> supertypes
    constants: dict[str, tuple[str, ...]] = field(default_factory=dict)  # name -> types
    predicates: dict[str, Signature] = field(default_factory=dict)
    functions: dict[str, Signature] = field(default_factory=dict)
    operators: list[Operator] = field(default_factory=list)
    derived: dict[str, Derived] = field(default_factory=dict)
    goal_extras: list[Formula] = field(default_factory=list)  # conjoined to every goal
    zero_init: set[str] = field(default_factory=set)  # functions that start at 0 (clocks)
    case_sensitive: bool = False  # names differing only in case declared (read_case)


@dataclass
class InitValue:
    fluent: FluentRef
    value: Fraction


@dataclass(frozen=True)
class TimedFact:
    """A timed initial literal or value ``(at TIME fact)``, as the effect it has."""

    time: Fraction
    effect: Literal_ | Assignment
    pos: Position


@dataclass
class Problem:
    name: str
    domain_name: str
    filename: str
    objects: dict[str, tuple[str, ...]] = field(default_factory=dict)
    init_facts: list[PredRef] = field(default_factory=list)
    init_values: list[InitValue] = field(default_factory=list)
    timed_facts: list[TimedFact] = field(default_factory=list)
    goal: Formula = field(default_factory=lambda: Constant(True))
    metric: tuple[str, NumExpr | None, str] | None = None  # direction, expr, text
    requirements: tuple[str, ...] = ()
