"""The AMAO benchmark grid: seeded base tasks, every variant, witnesses and a manifest.

Randomness comes only from :class:`random.Random` seeded by a string built from the
seed, the size, the task number and the attempt, so a command always writes the same
bytes. A base task is redrawn when its goal holds initially or when the witness
construction fails for some variant; every redraw is recorded with its reason.
"""

from __future__ import annotations

import csv
import io
import multiprocessing
import random
import tempfile
from collections.abc import Callable, Sequence
from contextlib import nullcontext
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from . import ir
from .amao_problem import (
    FORMULATIONS,
    BaseTask,
    Goal,
    Variant,
    decimal,
    domain_path,
    problem_text,
)
from .amao_witness import NoWitness, check, construct
from .pipeline import load_task
from .plan import Plan, write_val

DEFAULT_LINKS = (3, 4, 5, 6, 7, 8, 10, 12)
DEFAULT_MCU = (Fraction(1, 10), Fraction(1, 2), Fraction(1))
DEFAULT_MCUA = (Fraction(1, 10), Fraction(1, 2))
MAX_ATTEMPTS = 50


@dataclass(frozen=True)
class Grid:
    links: Sequence[int] = DEFAULT_LINKS
    tasks: int = 5
    nog: bool = True
    mcu: Sequence[Fraction] = DEFAULT_MCU
    mcua: Sequence[Fraction] = DEFAULT_MCUA
    formulations: Sequence[str] = FORMULATIONS
    seed: int = 2024

    def variants(self) -> list[Variant]:
        out = [Variant("nog")] if self.nog else []
        out += [Variant("mcu", s) for s in self.mcu]
        return out + [Variant("mcua", a) for a in self.mcua]


@dataclass
class Redraw:
    links: int
    index: int
    attempt: int
    variant: str
    reason: str


@dataclass
class Built:
    task: BaseTask
    witnesses: dict[str, Plan]  # variant name -> plan
    redraws: list[Redraw] = field(default_factory=list)


def _angle(rng: random.Random, low: int = 0, high: int = 3599) -> Fraction:
    return Fraction(rng.randint(low, high), 10)


def _goals_for(rng: random.Random, k: int, plane: str, target: Fraction) -> list[Goal]:
    """Thresholds derived from the target; vertical ones open toward the rest side."""
    width = Fraction(rng.randint(20, 150), 10)
    if plane == "v":
        if target > 180:
            return [Goal(k, "v", ">", target - width)]
        return [Goal(k, "v", "<", target + width)]
    kind = rng.choice(("window", "above", "below"))
    goals = []
    if kind in ("window", "above"):
        goals.append(Goal(k, "h", ">", target - width))
    if kind in ("window", "below"):
        goals.append(Goal(k, "h", "<", target + width))
    return goals


def _target(rng: random.Random, plane: str) -> Fraction:
    """A target angle: away from the wrap (horizontal), not at 0 or 180 (vertical)."""
    if plane == "h":
        return _angle(rng, 160, 3440)
    value = _angle(rng, 1, 3599)
    return value if value != 180 else Fraction(1795, 10)


def _pick_fluents(rng: random.Random, links: int) -> list[tuple[int, str]]:
    movable = list(range(1, links))  # the anchor l<links> cannot be turned
    count = min(len(movable), max(2, round(len(movable) / 2)))
    chosen = sorted(rng.sample(movable, count))
    planes = [rng.choice((("h",), ("v",), ("h", "v"))) for _ in chosen]
    if all(p == ("h",) for p in planes) or all(p == ("v",) for p in planes):
        planes[-1] = ("h", "v")
    return [(k, p) for k, ps in zip(chosen, planes, strict=True) for p in ps]


def draw_task(seed: int, links: int, index: int, attempt: int) -> BaseTask:
    rng = random.Random(f"amao/{seed}/{links}/{index}/{attempt}")
    init = {(i, p): _angle(rng) for i in range(1, links + 1) for p in ("h", "v")}
    target: dict[tuple[int, str], Fraction] = {}
    goals: list[Goal] = []
    for k, plane in _pick_fluents(rng, links):
        target[k, plane] = _target(rng, plane)
        goals += _goals_for(rng, k, plane, target[k, plane])
    return BaseTask(links, index, init, target, tuple(goals), attempt)


def load_text_task(domain: Path, text: str, tmp: Path) -> ir.Task:
    tmp.write_text(text, encoding="utf-8")
    return load_task(domain, tmp)


def witnesses_for(task: BaseTask, grid: Grid, tmp: Path) -> dict[str, Plan]:
    """One witness per variant, valid on every formulation, or NoWitness."""
    out: dict[str, Plan] = {}
    for variant in grid.variants():
        tasks = {
            f: load_text_task(domain_path(variant, f), problem_text(task, variant, f), tmp)
            for f in grid.formulations
        }
        try:
            plan = construct(tasks.get("modified") or next(iter(tasks.values())), task, variant)
            check(tasks, plan)
        except NoWitness as exc:
            raise NoWitness(f"{variant.name}: {exc}") from None
        out[variant.name] = plan
    return out


def build_task(grid: Grid, links: int, index: int, tmp: Path) -> Built:
    redraws: list[Redraw] = []
    for attempt in range(MAX_ATTEMPTS):
        task = draw_task(grid.seed, links, index, attempt)
        if all(g.holds(task.init[g.link, g.plane]) for g in task.goals):
            redraws.append(Redraw(links, index, attempt, "-", "goal holds initially"))
            continue
        try:
            return Built(task, witnesses_for(task, grid, tmp), redraws)
        except NoWitness as exc:
            variant, _, reason = str(exc).partition(": ")
            redraws.append(Redraw(links, index, attempt, variant, reason))
    raise RuntimeError(f"no witness for n{links}-t{index} after {MAX_ATTEMPTS} draws")


MANIFEST_FIELDS = (
    "problem",
    "domain",
    "witness",
    "formulation",
    "gravity",
    "speed_g",
    "accel_g",
    "links",
    "task",
    "goal_conjuncts",
    "witness_steps",
    "witness_end",
    "redraws",
)


def manifest_row(built: Built, variant: Variant, formulation: str, paths: dict[str, str]) -> dict:
    plan = built.witnesses[variant.name]
    param = "" if variant.param is None else decimal(variant.param)
    return {
        **paths,
        "formulation": formulation,
        "gravity": variant.level,
        "speed_g": param if variant.level == "mcu" else "",
        "accel_g": param if variant.level == "mcua" else "",
        "links": built.task.links,
        "task": built.task.index,
        "goal_conjuncts": len(built.task.goals),
        "witness_steps": len(plan.steps),
        "witness_end": write_val(plan).splitlines()[-1].removeprefix("; end ").strip(),
        "redraws": built.task.attempt,
    }


def csv_text(rows: list[dict], fields: Sequence[str]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(fields), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


Progress = Callable[[str], None]


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def write_built(built: Built, grid: Grid, out: Path) -> list[dict]:
    """Write one base task's problems and witnesses; return its manifest rows."""
    rows = []
    for variant in grid.variants():
        witness = f"witnesses/{variant.name}/{built.task.name}.plan"
        _write(out / witness, write_val(built.witnesses[variant.name]))
        for formulation in grid.formulations:
            problem = f"problems/{formulation}/{variant.name}/{built.task.name}.pddl"
            _write(out / problem, problem_text(built.task, variant, formulation))
            domain = f"domains/{variant.level}-{formulation}.pddl"
            paths = {"problem": problem, "domain": domain, "witness": witness}
            rows.append(manifest_row(built, variant, formulation, paths))
    return rows


def _build_job(job: tuple[Grid, int, int]) -> Built:
    grid, links, index = job
    with tempfile.TemporaryDirectory(prefix="amao-") as tmp:
        return build_task(grid, links, index, Path(tmp) / "problem.pddl")


def generate_suite(
    grid: Grid, out: Path, progress: Progress = lambda _: None, jobs: int = 1
) -> list[Redraw]:
    """Write the whole grid under ``out``: problems, witnesses, manifest.csv, redraws.csv."""
    out.mkdir(parents=True, exist_ok=True)
    todo = [(grid, links, index) for links in grid.links for index in range(1, grid.tasks + 1)]
    rows: list[dict] = []
    redraws: list[Redraw] = []
    with multiprocessing.Pool(jobs) if jobs > 1 else nullcontext() as pool:
        results = pool.imap(_build_job, todo) if pool else map(_build_job, todo)
        for built in results:
            redraws += built.redraws
            rows += write_built(built, grid, out)
            progress(f"{built.task.name}: {built.task.attempt} redraw(s)")
    rows.sort(
        key=lambda r: (
            r["formulation"],
            r["gravity"],
            r["speed_g"],
            r["accel_g"],
            r["links"],
            r["task"],
        )
    )
    _write(out / "manifest.csv", csv_text(rows, MANIFEST_FIELDS))
    fields = ("links", "index", "attempt", "variant", "reason")
    _write(out / "redraws.csv", csv_text([vars(r) for r in redraws], fields))
    return redraws
