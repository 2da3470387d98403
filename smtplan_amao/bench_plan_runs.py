"""The three kinds of planner runs (ours, ENHSP, a command template), measured alike.

Each returns a :class:`RunResult`: the planner's claim (``solved``, ``unsolvable``,
``timeout``, ``memout``, ``crashed``, ``error``), why, the measurements of
:func:`smtplan_amao.bench_spawn.spawn`, and the plan in our VAL style (exact times, the
real end time as ``; end T``) for the validators.
"""

from __future__ import annotations

import json
import re
import sys
from dataclasses import asdict, dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .bench_spawn import MEMORY_MARKERS, Finished, Limits, spawn
from .plan import Plan, format_time, read_plan, write_val

if TYPE_CHECKING:
    from .bench_runs import PlannerSpec, Problem

SMTPLAN_CODES = {
    0: "solved",
    10: "unsolvable",
    22: "memout",
    23: "timeout",
    30: "error",
    34: "error",
    35: "crashed",
}


@dataclass
class RunResult:
    claimed: str
    reason: str = ""
    exit_code: int | None = None
    wall_s: float = 0.0
    cpu_s: float = 0.0
    peak_mb: float = 0.0
    plan_text: str | None = None
    plan_length: int | None = None
    makespan: str | None = None
    makespan_float: float | None = None
    bound: int | None = None  # ours: the number of happenings of the plan
    bounds: list[dict[str, Any]] = field(default_factory=list)  # ours: one per bound tried
    figures: dict[str, Any] = field(default_factory=dict)  # ENHSP's own figures
    stderr_tail: str = ""

    def fields(self) -> dict[str, Any]:
        return {k: v for k, v in asdict(self).items() if k != "plan_text"} | {
            "plan": self.plan_text
        }

    def measured(self, done: Finished) -> RunResult:
        self.exit_code, self.wall_s, self.cpu_s = done.returncode, done.wall_s, done.cpu_s
        self.peak_mb = round(done.peak_mb, 1)
        self.stderr_tail = done.stderr[-600:]
        return self

    def with_plan(self, plan: Plan) -> RunResult:
        self.plan_text = write_val(plan)
        self.plan_length = len(plan.steps)
        self.makespan, self.makespan_float = format_time(plan.end()), float(plan.end())
        return self


def limit_status(done: Finished, limits: Limits) -> tuple[str, str] | None:
    """timeout / memout / error when the run hit a limit or never started."""
    if done.returncode is None:
        return "error", done.stderr.strip() or "not started"
    if done.out_of_memory:
        return "memout", f"resident memory above {limits.memory_mb} MB"
    if done.out_of_time:
        return (
            "timeout",
            f"CPU {done.cpu_s:.1f} s, wall {done.wall_s:.1f} s (limits "
            f"{limits.cpu_s:g} s CPU, {limits.wall():g} s wall)",
        )
    if done.returncode != 0:
        for marker in MEMORY_MARKERS:
            if marker in done.stderr or marker in done.stdout:
                return "memout", _line_with(done.stderr + done.stdout, marker)
    return None


def run_smtplan(spec: PlannerSpec, problem: Problem, limits: Limits, work: Path) -> RunResult:
    plan_file = work / "plan.txt"
    cmd = [
        sys.executable,
        "-m",
        "smtplan_amao.cli",
        "plan",
        problem.domain,
        problem.problem,
        "--encoding",
        spec.config,
        *(("--backend", spec.backend) if spec.backend else ()),
        "--format",
        "json",
        # the wall limit, not the CPU one: the CPU limit (setrlimit) binds, as for every
        # planner; the planner's own wall deadline would cut it short on a busy machine
        "--time-limit",
        f"{limits.wall():g}",
        "--memory-limit",
        str(limits.memory_mb),
        "--plan-file",
        str(plan_file),
        "-v",  # the bounds on stderr as they finish: a run the limits end keeps them
    ]
    done = spawn(cmd, limits, work)
    result = RunResult(*_smtplan_claim(done, limits)).measured(done)
    data = _json(done.stdout)
    result.bound = data.get("bound")
    result.bounds = data.get("bounds") or bounds_from_log(done.stderr)
    if result.claimed == "solved":
        result.with_plan(read_plan(plan_file))
    return result


_BOUND_LINE = re.compile(
    r"^bound (\d+): ([\w-]+) \(encode ([\d.]+)s, solve ([\d.]+)s"
    r"(?:, (\d+) variables, (\d+) assertions)?\)",
    re.M,
)


def bounds_from_log(stderr: str) -> list[dict[str, Any]]:
    """The per-bound records of ``plan -v`` (what a run ended by a limit still tells)."""
    return [
        {
            "bound": int(m[1]),
            "result": m[2],
            "encode_s": float(m[3]),
            "solve_s": float(m[4]),
            "variables": int(m[5]) if m[5] else None,
            "assertions": int(m[6]) if m[6] else None,
        }
        for m in _BOUND_LINE.finditer(stderr)
    ]


def _smtplan_claim(done: Finished, limits: Limits) -> tuple[str, str]:
    hit = limit_status(done, limits) if done.returncode not in SMTPLAN_CODES else None
    if hit is not None:
        return hit
    claim = SMTPLAN_CODES.get(done.returncode or 0, "crashed")
    if done.returncode in SMTPLAN_CODES and done.returncode != 0:
        return claim, _last_line(done.stderr) or f"exit code {done.returncode}"
    if claim == "solved":
        return claim, "plan"
    return "crashed", f"exit code {done.returncode}: {_last_line(done.stderr)}"


def run_enhsp_spec(spec: PlannerSpec, problem: Problem, limits: Limits, work: Path) -> RunResult:
    from .enhsp import EnhspUnavailable, command, find_jar, parse_output

    plan_file = work / "enhsp.plan"
    try:
        jar = find_jar(spec.jar)
        heap = max(256, int(limits.memory_mb * 0.85))
        cmd = command(
            jar, Path(problem.domain), Path(problem.problem), plan_file, spec.config, heap
        )
    except (EnhspUnavailable, ValueError) as exc:
        return RunResult("error", str(exc))
    done = spawn(cmd, limits, work, address_space=False)
    saved = plan_file.read_text() if plan_file.is_file() else None
    parsed = parse_output(done.stdout + done.stderr, saved, done.returncode, done.out_of_time)
    claim = (parsed.status, parsed.message)
    if parsed.status != "solved":
        claim = limit_status(done, limits) or claim
    result = RunResult(*claim).measured(done)
    result.figures = {k: _plain(v) for k, v in asdict(parsed.figures).items()}
    if parsed.status == "solved" and parsed.plan is not None:
        result.with_plan(parsed.plan)
    return result


def run_cmd(spec: PlannerSpec, problem: Problem, limits: Limits, work: Path) -> RunResult:
    from .bench_runs import template_command
    from .errors import InputError

    plan_file = work / "planner.plan"
    cmd = template_command(spec.config, problem.domain, problem.problem, str(plan_file))
    done = spawn(cmd, limits, work)
    hit = limit_status(done, limits)
    if hit is not None:
        return RunResult(*hit).measured(done)
    if done.returncode != 0:
        why = f"exit code {done.returncode}: {_last_line(done.stderr)}"
        return RunResult("crashed", why).measured(done)
    if not plan_file.is_file() or not plan_file.read_text().strip():
        return RunResult("unsolvable", "exit code 0 without a plan").measured(done)
    try:
        plan = read_plan(plan_file)
    except InputError as exc:
        return RunResult("crashed", f"unreadable plan: {exc}").measured(done)
    return RunResult("solved", "plan").measured(done).with_plan(plan)


def _json(text: str) -> dict[str, Any]:
    try:
        data = json.loads(text)
    except ValueError:
        return {}
    return data if isinstance(data, dict) else {}


def _plain(value: Any) -> Any:
    return str(value) if isinstance(value, Fraction) else value


def _last_line(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return lines[-1][:300] if lines else ""


def _line_with(text: str, needle: str) -> str:
    return next((line.strip()[:300] for line in text.splitlines() if needle in line), needle)
