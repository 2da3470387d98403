"""AMAO base tasks, gravity variants and the PDDL+ problem files written from them.

A *base task* is what the paper randomises: an initial configuration of the chain and
a goal (strict thresholds on some angles). A *variant* is a gravity level with its
parameter. A problem file is one base task under one variant and one formulation.
Every number is an exact :class:`~fractions.Fraction`; files print them as decimals.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

PLANES = ("h", "v")
LEVELS = ("nog", "mcu", "mcua")
FORMULATIONS = ("original", "modified")
MANIPULATION_SPEED = Fraction(20)  # degrees per second, the robot's (speed-i)
DOMAINS_DIR = Path(__file__).resolve().parent.parent / "domains"


@dataclass(frozen=True)
class Goal:
    """``(op (angle l<link> plane) value)`` with ``op`` one of ``>`` and ``<``."""

    link: int
    plane: str
    op: str
    value: Fraction

    def holds(self, angle: Fraction) -> bool:
        return angle > self.value if self.op == ">" else angle < self.value

    def pddl(self) -> str:
        return f"({self.op} (angle l{self.link} {self.plane}) {decimal(self.value)})"


@dataclass(frozen=True)
class BaseTask:
    """One manipulation task: chain size, initial angles, target angles, goal."""

    links: int
    index: int  # 1-based task number within its size
    init: dict[tuple[int, str], Fraction]  # (link, plane) -> degrees in [0, 360)
    target: dict[tuple[int, str], Fraction]  # the random target the goal is derived from
    goals: tuple[Goal, ...]
    attempt: int = 0  # how many draws were rejected before this one

    @property
    def name(self) -> str:
        return f"n{self.links:02d}-t{self.index}"


@dataclass(frozen=True)
class Variant:
    """A gravity level and its parameter: MCU speed or MCUA acceleration (deg/s, deg/s^2)."""

    level: str
    param: Fraction | None = None

    @property
    def name(self) -> str:
        return self.level if self.param is None else f"{self.level}-{decimal(self.param)}"


def decimal(value: Fraction) -> str:
    """Exact decimal text of a Fraction whose denominator divides a power of ten."""
    value = Fraction(value)
    sign = "-" if value < 0 else ""
    value = abs(value)
    digits = 0
    while (value * 10**digits).denominator != 1:
        digits += 1
        if digits > 30:
            raise ValueError(f"{value} has no finite decimal expansion")
    whole = value * 10**digits
    text = str(whole.numerator).rjust(digits + 1, "0")
    if digits == 0:
        return sign + text
    return f"{sign}{text[:-digits]}.{text[-digits:]}"


def domain_path(variant: Variant, formulation: str) -> Path:
    return DOMAINS_DIR / f"{variant.level}-{formulation}.pddl"


def problem_name(task: BaseTask, variant: Variant, formulation: str) -> str:
    """``amao-n03-t1-mcu-0_1-modified``: VAL's parser rejects a name with a ``.``."""
    return f"amao-{task.name}-{variant.name.replace('.', '_')}-{formulation}"


def _chain_facts(links: int) -> list[str]:
    facts = [f"(connected l{i + 1} l{i})" for i in range(1, links)]
    facts += [f"(affects l{i} l{j})" for i in range(2, links + 1) for j in range(1, i)]
    facts += [f"(freeToMove l{i})" for i in range(1, links + 1)]
    return facts


def _numeric_facts(task: BaseTask, variant: Variant) -> list[str]:
    facts = [
        f"(= (angle l{i} {p}) {decimal(task.init[i, p])})"
        for i in range(1, task.links + 1)
        for p in PLANES
    ]
    facts.append(f"(= (speed-i) {decimal(MANIPULATION_SPEED)})")
    if variant.level == "mcu":
        facts.append(f"(= (speed-g) {decimal(variant.param)})")
    elif variant.level == "mcua":
        facts += [f"(= (gspeed l{i}) 0)" for i in range(1, task.links + 1)]
        facts.append(f"(= (accel-g) {decimal(variant.param)})")
    return facts


def _token_facts(task: BaseTask, variant: Variant, formulation: str) -> list[str]:
    if formulation != "modified":
        return []
    facts = [f"(wrap-ready l{i} {p})" for i in range(1, task.links + 1) for p in PLANES]
    if variant.level == "mcua":
        facts += [f"(reset-ready l{i})" for i in range(1, task.links + 1)]
    return facts


def problem_text(task: BaseTask, variant: Variant, formulation: str) -> str:
    """The PDDL+ problem of ``task`` under ``variant`` for the given formulation."""
    objects = " ".join(f"l{i}" for i in range(1, task.links + 1))
    init = _chain_facts(task.links) + _token_facts(task, variant, formulation)
    init += _numeric_facts(task, variant)
    goal = "\n    ".join(g.pddl() for g in task.goals)
    body = "\n    ".join(init)
    return (
        f";; AMAO task {task.name}, gravity {variant.name}, {formulation} formulation.\n"
        f"(define (problem {problem_name(task, variant, formulation)})\n"
        f"  (:domain amao-{variant.level}-{formulation})\n"
        f"  (:objects {objects} - link)\n"
        f"  (:init\n    {body})\n"
        f"  (:goal (and\n    {goal})))\n"
    )


def write_problem(path: Path, task: BaseTask, variant: Variant, formulation: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(problem_text(task, variant, formulation), encoding="utf-8")
