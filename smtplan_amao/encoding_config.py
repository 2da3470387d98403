"""Encoding presets: a dataclass of switches, loaded from TOML files in ``encodings/``.

Every switch is documented in ``encodings/README.md``. A preset is chosen by name
(``--encoding NAME``); :func:`presets` maps every name found in ``encodings/`` to its
:class:`EncodingConfig`. A file whose one switch is ``portfolio`` (a list of preset
names) names a race of presets instead (:class:`Portfolio`, :func:`member_names`).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, fields, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from . import ir
from .errors import InputError

ENCODINGS_DIR = Path(__file__).resolve().parent.parent / "encodings"
DEFAULT_PRESET = "default"  # the switches' defaults: the complete search
PORTFOLIO_KEYS = frozenset({"portfolio", "description"})


@dataclass(frozen=True)
class EncodingConfig:
    """The switches of the happening-bounded encoding."""

    name: str = DEFAULT_PRESET
    description: str = ""
    actions_per_happening: int = 2  # action slots per happening, applied in order
    shared_time_points: bool = True  # may t_{i+1} equal t_i?
    cascade_depth: int = 2  # event levels per cascade (Modified wraps need 2)
    cascade_between_actions: bool = True  # run a cascade after every action slot
    zero_crossing: str = "guarded"  # "guarded": only when the condition's atoms hold; "all"
    incremental: bool = True  # one solver for all bounds (else a fresh one per bound)
    cone_of_influence: bool = True  # drop fluents and operators that cannot reach the goal
    fold_still: bool = True  # fold what keeps its initial value in every run (still.py)
    merge_processes: bool = True  # one activity per precondition (processes merged)
    slot_symmetry: bool = True  # slot k+1 used only if slot k is used
    solver_preprocess: bool = True  # z3: simplify, propagate values, eliminate definitions
    eliminate_unconstrained: bool = False  # ... and then z3's elim-uncnstr
    z3_options: tuple[tuple[str, Any], ...] = ()  # z3's smt parameters (a TOML table)
    max_taylor_degree: int = 6  # deepest chain of flows integrated in closed form
    trim_plan: bool = True  # post-pass: drop the steps the validator shows unneeded
    restarts: str = "nonlinear"  # "off", "nonlinear" (motion not linear in time), "always"
    restart_base_s: float = 2.0  # a check timed out after this restarts (new seed), 2x longer
    restart_scale: float = 0.0  # ... or after this times the previous bound's solve time
    min_separation: float | str = 0  # least time between two happenings with actions
    wrap_in_interval: bool = True  # an interval may carry one wrap of each wrap fluent
    settle_rounds: int = 0  # re-settlings after Boolean process effects that steer activity
    settle_on_rejection: bool = True  # ... 1 from bound 0 on once the validator rejects a model
    non_polynomial: str = "inactive"  # processes with flows not polynomial: kept off, or "refuse"
    activity_rounds: int = 0  # activities also as the validator's rounds from exact truth
    rounds_on_rejection: int = 2  # ... switched on in place once the validator rejects a model
    goal_agenda: bool = False  # satisficing: the goal's groups reached one search at a time
    agenda_bound: int = 6  # ... each search up to this many happenings, else the whole search
    agenda_first_bound: int = -1  # ... at first this many, raised by one as all fail (-1: off)
    agenda_wait_points: int = 8  # ... each with at most this many waiting points
    agenda_wait_s: float = 0.4  # ... found in at most this many seconds of simulation
    agenda_trim_s: float = 0.0  # ... each plan trimmed for at most this long (0: not at all)
    agenda_rational_ends: bool = True  # ... each but the last ending where the next can start
    agenda_race_seed: int = 0  # ... each raced against itself with this z3 seed (0: not)
    agenda_hold: bool = False  # ... each without the actions that would move the goals reached
    lookahead: int = 0  # satisficing: also check this many bounds above the lowest open one
    lookahead_base_s: float = 1.0  # ... in time slices of this length, doubled every round
    bound_stride: int = 1  # check every stride-th bound of the search (a portfolio's share)
    bound_offset: int = 0  # ... starting with this one (0 <= offset < stride)
    wait_points: int = 64  # happening 0 may start at one of this many happenings of the empty plan
    wait_budget_s: float = 5.0  # ... simulated for at most this many seconds (slow exact roots)
    random_seed: int = 0  # z3's random seed (restarts count up from it); pysmt ignores it
    backend: str = ""  # the preset's solver (z3, pysmt, yices) unless --backend names one
    nonlinear: tuple[tuple[str, Any], ...] = ()  # switches replaced where motion is nonlinear

    @property
    def tactics(self) -> tuple[str, ...]:
        """z3's preprocessing tactics before ``smt`` (none without ``solver_preprocess``)."""
        if not self.solver_preprocess:
            return ()
        from .backend_z3 import PREPROCESS

        return PREPROCESS + (("elim-uncnstr",) if self.eliminate_unconstrained else ())

    def for_task(self, task: ir.Task) -> EncodingConfig:
        """The switches for ``task``: those of the ``nonlinear`` table in place of the
        others when its motion is not linear in time (chained flows such as MCUA's, whose
        formulas are nonlinear real arithmetic), the preset's as they are otherwise."""
        if not self.nonlinear or task.motion_is_linear():
            return self
        return replace(self, nonlinear=(), **dict(self.nonlinear))

    @property
    def separation(self) -> Fraction:
        """``min_separation`` as an exact number (TOML floats are read by their text)."""
        return Fraction(str(self.min_separation))

    def __post_init__(self) -> None:
        if self.actions_per_happening < 1:
            raise InputError("actions_per_happening must be at least 1")
        if self.cascade_depth < 1:
            raise InputError("cascade_depth must be at least 1")
        if self.lookahead < 0 or self.lookahead_base_s <= 0:
            raise InputError("lookahead must not be negative and lookahead_base_s positive")
        if self.restart_scale < 0:
            raise InputError("restart_scale must not be negative")
        if not 0 <= self.bound_offset < self.bound_stride:
            raise InputError(
                "bound_offset must be at least 0 and below bound_stride",
                found=f"bound_offset = {self.bound_offset}, bound_stride = {self.bound_stride}",
            )
        if not -1 <= self.agenda_first_bound <= self.agenda_bound:
            raise InputError(
                "agenda_first_bound must be between -1 (off) and agenda_bound",
                found=f"agenda_first_bound = {self.agenda_first_bound}",
            )
        if self.agenda_race_seed < 0:
            raise InputError(
                "agenda_race_seed must not be negative", found=str(self.agenda_race_seed)
            )
        if self.random_seed < 0:
            raise InputError("random_seed must not be negative", found=str(self.random_seed))
        if self.wait_points < 0:
            raise InputError("wait_points must not be negative", found=str(self.wait_points))
        if self.wait_budget_s <= 0 or self.agenda_wait_s <= 0:
            raise InputError("wait_budget_s and agenda_wait_s must be positive")
        if self.agenda_trim_s < 0:
            raise InputError("agenda_trim_s must not be negative", found=str(self.agenda_trim_s))
        if self.settle_rounds < 0:
            raise InputError("settle_rounds must not be negative")
        if self.activity_rounds < 0 or self.rounds_on_rejection < 0:
            raise InputError("activity_rounds and rounds_on_rejection must not be negative")
        if self.restarts not in ("off", "nonlinear", "always"):
            raise InputError(
                "unknown restarts mode", expected="off, nonlinear or always", found=self.restarts
            )
        try:
            separation = self.separation
        except (ValueError, ZeroDivisionError):
            raise InputError(
                "min_separation is not a number", found=str(self.min_separation)
            ) from None
        if separation < 0:
            raise InputError("min_separation must not be negative", found=str(separation))
        if separation > 0 and self.actions_per_happening != 1:
            raise InputError(
                "min_separation separates actions, so it needs one action per happening",
                expected="actions_per_happening = 1",
                found=f"actions_per_happening = {self.actions_per_happening}",
            )
        if self.non_polynomial not in ("inactive", "refuse"):
            raise InputError(
                "unknown non_polynomial mode",
                expected="inactive or refuse",
                found=self.non_polynomial,
            )
        if self.zero_crossing not in ("guarded", "all"):
            raise InputError(
                "unknown zero_crossing style", expected="guarded or all", found=self.zero_crossing
            )
        self._check_solver_switches()

    def _check_solver_switches(self) -> None:
        """A known back end; a ``nonlinear`` table of known switches with valid values."""
        if self.backend:
            from .backend_registry import check_backend  # (z3 imported only when named)

            check_backend(self.backend)
        fixed = {"name", "description", "nonlinear"}
        unknown = sorted({k for k, _ in self.nonlinear} - (SWITCHES - fixed))
        if unknown:
            raise InputError(
                "unknown switches in the nonlinear table",
                expected="switches of encodings/README.md",
                found=", ".join(unknown),
            )
        if self.nonlinear:  # its values checked as well
            replace(self, nonlinear=(), **dict(self.nonlinear))


SWITCHES = frozenset(f.name for f in fields(EncodingConfig))


def _read(path: Path) -> dict[str, Any]:
    try:
        return tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"cannot read encoding preset {path}: {exc}") from exc


def load_preset(path: Path) -> EncodingConfig:
    """Read one preset file; unknown keys are an input error, not silently ignored."""
    data = _read(path)
    unknown = sorted(set(data) - SWITCHES)
    if unknown:
        raise InputError(f"unknown keys in {path.name}", found=", ".join(unknown))
    data.setdefault("name", path.stem)
    for table in ("z3_options", "nonlinear"):  # frozen and hashable: (name, value) pairs
        if isinstance(data.get(table), dict):
            data[table] = _pairs(data[table])
    return EncodingConfig(**data)


def _pairs(table: dict[str, Any]) -> tuple[tuple[str, Any], ...]:
    """A TOML table as sorted (name, value) pairs, a table inside it (a ``nonlinear``
    table's ``z3_options``) as pairs too."""
    return tuple(sorted((k, _pairs(v) if isinstance(v, dict) else v) for k, v in table.items()))


@dataclass(frozen=True)
class Portfolio:
    """A race of presets under one name: one process per member, the first plan wins."""

    name: str
    description: str
    members: tuple[str, ...]


def _portfolio(path: Path, data: dict[str, Any], singles: dict[str, EncodingConfig]) -> Portfolio:
    unknown = sorted(set(data) - PORTFOLIO_KEYS)
    if unknown:
        raise InputError(f"unknown keys in portfolio {path.name}", found=", ".join(unknown))
    members = data["portfolio"]
    if not isinstance(members, list) or not members or not all(m in singles for m in members):
        raise InputError(
            f"bad portfolio in {path.name}",
            expected="a list of preset names (" + " or ".join(sorted(singles)) + ")",
            found=repr(members),
        )
    return Portfolio(path.stem, str(data.get("description", "")), tuple(members))


Registries = tuple[dict[str, EncodingConfig], dict[str, Portfolio]]
_READ: dict[Path, tuple[tuple, Registries]] = {}  # directory -> (its files' stats, registries)


def _registries(directory: Path = ENCODINGS_DIR) -> Registries:
    """The presets and portfolios of ``directory``, read once while its files stay as
    they are (``plan`` asks for the names, then for each member's preset)."""
    paths = sorted(directory.glob("*.toml")) if directory.is_dir() else []
    stats = tuple((p.name, (st := p.stat()).st_mtime_ns, st.st_size) for p in paths)
    found = _READ.get(directory)
    if found is None or found[0] != stats:
        found = _READ[directory] = (stats, _read_registries(paths))
    singles, races = found[1]
    return dict(singles), dict(races)  # the callers' own copies


def _read_registries(paths: list[Path]) -> Registries:
    singles = {DEFAULT_PRESET: EncodingConfig()}
    races: dict[str, tuple[Path, dict[str, Any]]] = {}
    for path in paths:
        if "portfolio" in (data := _read(path)):
            races[path.stem] = (path, data)  # checked once every single preset is known
            continue
        preset = load_preset(path)
        singles[preset.name] = preset
    return singles, {name: _portfolio(p, d, singles) for name, (p, d) in races.items()}


def presets(directory: Path = ENCODINGS_DIR) -> dict[str, EncodingConfig]:
    """Registry name -> preset, from every ``*.toml`` file of ``directory`` that is not
    a portfolio."""
    return _registries(directory)[0]


def portfolios(directory: Path = ENCODINGS_DIR) -> dict[str, Portfolio]:
    """Registry name -> portfolio, from the files of ``directory`` with ``portfolio``."""
    return _registries(directory)[1]


def member_names(spec: str, directory: Path = ENCODINGS_DIR) -> list[str]:
    """The presets ``--encoding SPEC`` runs: names separated by commas, a portfolio's
    name standing for its members."""
    singles, races = _registries(directory)
    out: list[str] = []
    for name in (n.strip() for n in spec.split(",")):
        if name in races:
            out += races[name].members
        elif name in singles:
            out.append(name)
        else:
            known = " or ".join(sorted([*singles, *races]))
            raise InputError("unknown encoding preset", expected=known, found=name)
    return out


def get_preset(name: str) -> EncodingConfig:
    registry = presets()
    if name not in registry:
        raise InputError(
            "unknown encoding preset", expected=" or ".join(sorted(registry)), found=name
        )
    return registry[name]
