"""Pass (grounding): a process whose continuous effects sit under ``when`` is split.

``(when c (increase x (* #t r)))`` in a process means: while the process runs, ``x``
flows at ``r`` at the instants where ``c`` holds. The ground process becomes one process
per truth assignment of its ``k`` conditions (``k`` at most :data:`MAX_CONDITIONS`),
whose precondition adds the assignment and whose rates are those the assignment turns
on; at every instant exactly one of them runs, so encoder and validator see ordinary
processes with the same meaning.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product

from . import ir
from .errors import UnsupportedFeature
from .simplify import conj, divisors_defined, negate

MAX_CONDITIONS = 6  # 2^6 ground variants of one process at most


@dataclass(frozen=True)
class ConditionalRates:
    """Rate terms that flow only while ``condition`` holds (a ``when`` of a process)."""

    condition: ir.Condition
    rates: tuple[ir.RateTerm, ...]


def flatten(condition: ir.Condition, inner: list) -> list[ConditionalRates]:
    """The rates of one ``when`` (nested ones conjoin their conditions)."""
    plain = tuple(r for r in inner if isinstance(r, ir.RateTerm))
    out = [ConditionalRates(condition, plain)] if plain else []
    for item in inner:
        if isinstance(item, ConditionalRates):
            out.append(ConditionalRates(conj([condition, item.condition]), item.rates))
    return out


def split_process(
    name: str, pre: ir.Condition, rates: list, effects: tuple[ir.Effect, ...]
) -> list[ir.GroundProcess]:
    """The ground process, or its variants when some of its rates are conditional."""
    plain = tuple(r for r in rates if isinstance(r, ir.RateTerm))
    whens = [r for r in rates if isinstance(r, ConditionalRates)]
    if not whens:
        return [ir.GroundProcess(name, pre, plain, effects)]
    if len(whens) > MAX_CONDITIONS:
        raise UnsupportedFeature(
            f"unsupported PDDL+ feature: more than {MAX_CONDITIONS} conditional continuous"
            f" effects in one process ({name})",
            whens[0].rates[0].pos,
        )
    variants = []
    for choice in product((True, False), repeat=len(whens)):
        pairs = list(zip(whens, choice, strict=True))
        chosen = [w for w, on in pairs if on]
        literals = [w.condition if on else negate(w.condition) for w, on in pairs]
        flows = plain + tuple(r for w in chosen for r in w.rates)
        guard = conj([*divisors_defined([r.rate for r in flows]), pre, *literals])
        if guard == ir.FALSE or not (flows or effects):
            continue  # never runs, or changes nothing
        tag = "".join("1" if on else "0" for on in choice)
        variants.append(ir.GroundProcess(f"{name}[when {tag}]", guard, flows, effects))
    return variants
