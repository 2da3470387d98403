"""Closed-form flows: the motion of a fluent over an interval as a polynomial of its duration.

The vector field is ``F(f) = sum_p act_p * rate_{p,f}``, where ``act_p`` is a 0/1 symbol
(``@act:<process>``) standing for "process p is active on this interval". A polynomial
``g`` over fluents moves as its Taylor series ``g(tau) = sum_k D^k(g) tau^k / k!`` with
``D(g) = sum_f dg/df * F(f)`` (the Lie derivative). For constant rates the series stops
at k = 1 (linear motion); chained flows (speed' = a, angle' = speed) stop at the length of
the chain; a flow whose series does not stop (exponential motion) is unsupported.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from math import factorial

from .errors import UnsupportedFeature
from .ir import GroundProcess, RateTerm, Task
from .poly import Monomial, Poly

ACT = "@act:"
TAU = "@tau"


def act_symbol(process: GroundProcess) -> str:
    return ACT + process.name


def vector_field(processes: tuple[GroundProcess, ...]) -> dict[str, Poly]:
    """``F(f)`` for every fluent that some process moves."""
    sums: dict[str, dict[Monomial, Fraction]] = {}  # summed as terms, not as Polys: a
    # fluent moved by hundreds of processes (32 links) would be rebuilt at each addition
    for proc in processes:
        act = Poly.var(act_symbol(proc))
        for term in proc.rates:
            into = sums.setdefault(term.fluent, {})
            for mono, coeff in (act * term.rate).terms.items():
                into[mono] = into.get(mono, Fraction(0)) + coeff
    field = {f: Poly(terms) for f, terms in sorted(sums.items())}
    return {f: reduce_acts(p) for f, p in field.items() if p.terms}


def _reduce_monomial(mono: Monomial) -> Monomial:
    return tuple((v, 1 if v.startswith(ACT) else e) for v, e in mono)


def reduce_acts(poly: Poly) -> Poly:
    """Activity symbols are 0/1, so ``act^k = act``."""
    terms: dict[Monomial, Fraction] = {}
    for mono, coeff in poly.terms.items():
        key = _reduce_monomial(mono)
        terms[key] = terms.get(key, Fraction(0)) + coeff
    return Poly(terms)


def lie_derivative(g: Poly, field: dict[str, Poly]) -> Poly:
    """``D(g)``: the time derivative of ``g`` along the field."""
    total = Poly()
    for var in sorted(g.variables()):
        if var in field:
            total = total + g.derivative(var) * field[var]
    return reduce_acts(total)


_TRAJECTORIES: dict[tuple, Poly] = {}
_TRAJECTORIES_SIZE = 4096  # entries, cleared when full


def trajectory(g: Poly, field: dict[str, Poly], max_degree: int) -> Poly:
    """``g(tau)`` over an interval: a polynomial in ``@tau``, the fluents at its start and acts.

    Memoised on the field's entries that ``g``'s motion reads: a goal agenda's searches
    each restrict the task to a cone of their own, and the trajectories of the fluents
    they share are the same."""
    key = (g, max_degree, _reads(g, field))
    found = _TRAJECTORIES.get(key)
    if found is None:
        if len(_TRAJECTORIES) >= _TRAJECTORIES_SIZE:
            _TRAJECTORIES.clear()
        found = _TRAJECTORIES[key] = _taylor(g, field, max_degree)
    return found


def _reads(g: Poly, field: dict[str, Poly]) -> tuple[tuple[str, Poly], ...]:
    """The entries of ``field`` that ``g``'s motion reads, through the chain of rates."""
    seen: set[str] = set()
    todo = [v for v in g.variables() if v in field]
    while todo:
        v = todo.pop()
        if v not in seen:
            seen.add(v)
            todo += [u for u in field[v].variables() if u in field and u not in seen]
    return tuple((v, field[v]) for v in sorted(seen))


def _taylor(g: Poly, field: dict[str, Poly], max_degree: int) -> Poly:
    result = g
    term = g
    tau = Poly.var(TAU)
    for k in range(1, max_degree + 2):
        term = lie_derivative(term, field)
        if not term.terms:
            return result
        if k > max_degree:
            break
        result = result + term * tau**k * Fraction(1, factorial(k))
    raise UnsupportedFeature(
        f"a chain of flows deeper than {max_degree} (max_taylor_degree)",
        found=str(g),
        hint="raise max_taylor_degree in the encoding preset",
    )


Step = tuple[str, RateTerm, GroundProcess]  # a fluent, the rate term that moves it, its process


def check_polynomial(processes: tuple[GroundProcess, ...]) -> None:
    """Flows are polynomial in time exactly when no fluent's rate depends, through the
    chain of rates, on that fluent itself (x' = -k x is exponential, v' = -c v^2 is
    not polynomial, a rotation x' = y, y' = -x is trigonometric): name such a cycle."""
    cycle = rate_cycle(processes)
    if cycle is not None:
        raise cycle_error(cycle)


def non_polynomial(
    processes: tuple[GroundProcess, ...],
) -> list[tuple[GroundProcess, UnsupportedFeature]]:
    """The processes whose removal leaves polynomial flows (those on a rate cycle, cycle
    after cycle), each with the reason: the flows the encoding cannot integrate."""
    frozen: dict[str, tuple[GroundProcess, UnsupportedFeature]] = {}
    while (cycle := rate_cycle(tuple(p for p in processes if p.name not in frozen))) is not None:
        reason = cycle_error(cycle)
        for _, _, proc in cycle:
            frozen.setdefault(proc.name, (proc, reason))
    return list(frozen.values())


def polynomial_part(task: Task) -> tuple[Task, list[tuple[GroundProcess, UnsupportedFeature]]]:
    """The task with the rates of its :func:`non_polynomial` processes removed, and those
    processes. The encoding keeps them inactive throughout (their preconditions false on
    every interval), so only their flows are left out: a plan that never starts them is
    exact, one that needs them is not searched."""
    frozen = non_polynomial(task.processes)
    if not frozen:
        return task, []
    names = {p.name for p, _ in frozen}
    procs = tuple(replace(p, rates=()) if p.name in names else p for p in task.processes)
    return replace(task, processes=procs), frozen


def rate_cycle(processes: tuple[GroundProcess, ...]) -> list[Step] | None:
    """A chain of rates leading from a fluent back to it, if there is one."""
    reads: dict[str, list[Step]] = {}
    for proc in processes:
        for term in proc.rates:
            for var in sorted(term.rate.variables()):
                reads.setdefault(term.fluent, []).append((var, term, proc))
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(f: str, path: list[Step]) -> list[Step] | None:
        state[f] = 1
        for var, term, proc in reads.get(f, []):
            step = [*path, (f, term, proc)]
            if state.get(var) == 1:
                return step[next(i for i, s in enumerate(step) if s[0] == var) :]
            if var in reads and not state.get(var):
                found = visit(var, step)
                if found is not None:
                    return found
        state[f] = 2
        return None

    for fluent in sorted(reads):
        if not state.get(fluent):
            found = visit(fluent, [])
            if found is not None:
                return found
    return None


def cycle_error(steps: list[Step]) -> UnsupportedFeature:
    names = " <- ".join(f for f, _, _ in steps) + f" <- {steps[0][0]}"
    first = steps[0]
    return UnsupportedFeature(
        "a continuous flow that is not polynomial in time (a rate depends on the fluent it"
        f" changes: {names}; in {first[2].name})",
        position=first[1].pos,
        found=f"the rate {first[1].rate} of {first[0]}",
    )


def tau_degree(poly: Poly) -> int:
    return max((e for m in poly.terms for v, e in m if v == TAU), default=0)


def tau_derivative(poly: Poly) -> Poly:
    return poly.derivative(TAU)


def at_tau(poly: Poly, value: Poly) -> Poly:
    return poly.substitute({TAU: value})
