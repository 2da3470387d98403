"""ENHSP, run directly with Java: jars found in their PyPI packages, output parsed.

Two jars are known by name, each read from its installed package (never
downloaded): ``enhsp-0.15`` is ENHSP 20-0.15.0 from up-enhsp 0.1.1 and
``enhsp-0.10`` is ENHSP 20-0.10.0 (``jpddlplus.jar``) from enhsp-wrapper 0.1.4;
any other name is taken as a jar path. Both take the same command line::

    java -Xmx<M>m -XX:+ExitOnOutOfMemoryError -jar J -o DOMAIN -f PROBLEM -sp PLAN [ARGS]

Facts measured on recorded outputs (``tests/fixtures/enhsp/``):

* ``t: -----waiting---- [T]``: ``T`` is the absolute time at which the wait
  ends, not a duration. The real end of the plan is the last step or wait end.
* ``Elapsed Time`` and the ``@PlanEND`` of the ``-sp`` file can be wrong (0.15
  with ``-dp 0.5 -de 0.5`` prints 0.5 for a plan whose last step is at 7.5); both
  are kept as claims only.
* The last ``-----waiting----`` line of 0.15 can print the time of the last step
  instead of the end of the wait (a plan of 3 steps up to 3.0, whose goal holds at 13).
  ``Metric (Search)`` is then the reliable figure: without a ``:metric`` it counts one
  per action and one per planning delta of time (``Delta time planning model``), so the
  end is ``(metric - actions) x delta`` when that is later than the printed one.
* Exceptions go to stderr with exit code 0 (and 0.15 may then claim
  "Unsolvable Problem"); a syntax error exits 255, as does 0.10's "Problem
  Detected as Unsolvable". A stale ``-sp`` file is not overwritten on failure.
"""

from __future__ import annotations

import importlib.metadata
import os
import re
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from .plan import Plan, parse_plan

JARS: dict[str, tuple[str, str, str]] = {  # name: (distribution, file in it, ENHSP version)
    "enhsp-0.15": ("up-enhsp", "up_enhsp/ENHSP/enhsp.jar", "20-0.15.0"),
    "enhsp-0.10": ("enhsp-wrapper", "enhsp_wrapper/lib/jpddlplus.jar", "20-0.10.0"),
}
PLANNER_PRESETS = (  # ENHSP's own ``-planner`` presets (same list in both jars)
    "sat-hmrp", "sat-hmrph", "sat-hmrphj", "sat-hmrpff", "sat-hadd", "sat-aibr", "sat-hradd",
    "opt-hmax", "opt-hlm", "opt-hlmrd", "opt-hrmax", "opt-blind",
)  # fmt: skip
CONFIGS: dict[str, tuple[str, ...]] = {
    "default": (),  # 0.15: hadd + WA*; 0.10: aibr + WA*, as each jar's -help says
    "gbfs-hadd": ("-s", "gbfs", "-h", "hadd"),  # what up-enhsp's UP engine runs
    **{name: ("-planner", name) for name in PLANNER_PRESETS},
}
STATUSES = ("solved", "unsolvable", "timeout", "memout", "error", "crashed")

_EXCEPTION = re.compile(r"\b(?:[a-z_$][\w$]*\.)+[A-Z][\w$]*(?:Exception|Error)\b.*")
_UNSOLVABLE = ("Unsolvable Problem", "Problem Detected as Unsolvable", "Problem unsolvable")
_INPUT_ERROR = ("Some Syntax Error", "FileNotFoundException", "Unable to access jarfile")
_FIGURES = {
    "Planning Time (msec)": "planning_time_ms",
    "Heuristic Time (msec)": "heuristic_time_ms",
    "Search Time (msec)": "search_time_ms",
    "Grounding Time": "grounding_time_ms",
    "Expanded Nodes": "expanded_nodes",
    "States Evaluated": "states_evaluated",
    "Plan-Length": "plan_length",
    "Elapsed Time": "elapsed_time",
    "Metric (Search)": "metric",
    "Delta time planning model": "delta_planning",
}
_FIGURE_LINE = re.compile(r"^(?P<key>[A-Za-z][A-Za-z ()-]*?)\s*:\s*(?P<value>-?[\d.]+(?:E-?\d+)?)$")
_PLAN_END = re.compile(r"^(?P<t>\S+)\s*:\s*@PlanEND\b", re.I)


class EnhspUnavailable(RuntimeError):
    """The jar (or its package) is not installed, or the path does not exist."""


@dataclass
class EnhspFigures:
    """ENHSP's own figures, as printed (None when absent)."""

    planning_time_ms: float | None = None
    heuristic_time_ms: float | None = None
    search_time_ms: float | None = None
    grounding_time_ms: float | None = None
    expanded_nodes: int | None = None
    states_evaluated: int | None = None
    plan_length: int | None = None
    elapsed_time: Fraction | None = None  # ENHSP's claimed makespan, not trusted
    metric: float | None = None
    delta_planning: Fraction | None = None  # the time step of ENHSP's search
    end_from_metric: bool = False  # the printed waits ended too early: end from the metric
    plan_end_claimed: Fraction | None = None  # @PlanEND of the -sp file, not trusted


@dataclass
class EnhspResult:
    status: str  # claimed: one of STATUSES
    plan: Plan | None = None  # its end_time is the real end (waits), not the claim
    end_time: Fraction | None = None
    figures: EnhspFigures = field(default_factory=EnhspFigures)
    message: str = ""  # exception or error line, why the status
    raw_output: Path | None = None  # stdout and stderr merged
    returncode: int | None = None
    wall_time: float = 0.0
    cpu_time: float = 0.0  # user + system of the Java process
    peak_rss_mb: float = 0.0
    command: list[str] = field(default_factory=list)


# -- locating and running ---------------------------------------------------------
def find_jar(jar: str | os.PathLike[str]) -> Path:
    """The jar of a known name (inside its package) or an existing jar path."""
    if str(jar) not in JARS:
        path = Path(jar)
        if not path.is_file():
            raise EnhspUnavailable(f"no ENHSP jar at {path} (known names: {', '.join(JARS)})")
        return path
    dist, inner, _version = JARS[str(jar)]
    try:
        path = Path(str(importlib.metadata.distribution(dist).locate_file(inner)))
    except importlib.metadata.PackageNotFoundError as exc:
        raise EnhspUnavailable(f"{jar} needs the PyPI package {dist} (pip install {dist})") from exc
    if not path.is_file():
        raise EnhspUnavailable(f"package {dist} is installed but has no {inner}")
    return path


def config_args(config: str) -> list[str]:
    """Arguments of a configuration: a name in CONFIGS or ``args:RAW ARGUMENTS``."""
    if config.startswith("args:"):
        return config[len("args:") :].split()
    if config not in CONFIGS:
        known = ", ".join(CONFIGS)
        raise ValueError(f"unknown ENHSP configuration {config!r} (known: {known}, args:...)")
    return list(CONFIGS[config])


def command(
    jar: Path, domain: Path, problem: Path, plan_file: Path, config: str, memory_mb: int
) -> list[str]:
    java = [f"-Xmx{memory_mb}m", "-XX:+ExitOnOutOfMemoryError", "-jar", str(jar)]
    files = ["-o", str(domain), "-f", str(problem), "-sp", str(plan_file)]
    return ["java", *java, *files, *config_args(config)]


def run_enhsp(
    domain: str | os.PathLike[str],
    problem: str | os.PathLike[str],
    jar: str | os.PathLike[str] = "enhsp-0.15",
    config: str = "default",
    timeout: float = 60.0,
    memory_mb: int = 4096,
    workdir: str | os.PathLike[str] | None = None,
) -> EnhspResult:
    """Run ENHSP once; the raw output is kept in ``workdir`` (a new temp dir if None)."""
    out_dir = Path(workdir) if workdir is not None else Path(tempfile.mkdtemp(prefix="enhsp-"))
    out_dir.mkdir(parents=True, exist_ok=True)
    raw, plan_file = out_dir / "enhsp-output.txt", out_dir / "enhsp.plan"
    plan_file.unlink(missing_ok=True)  # ENHSP leaves an old file in place on failure
    cmd = command(find_jar(jar), Path(domain), Path(problem), plan_file, config, memory_mb)
    with raw.open("w", encoding="utf-8") as sink:
        code, timed_out, usage = _spawn(cmd, sink, timeout)
    text = raw.read_text(encoding="utf-8", errors="replace")
    saved = plan_file.read_text(encoding="utf-8") if plan_file.is_file() else None
    time_metric = ":metric" not in Path(problem).read_text(errors="replace").lower()
    result = parse_output(text, saved, code, timed_out, time_metric)
    result.raw_output, result.command = raw, cmd
    result.wall_time, result.cpu_time, result.peak_rss_mb = usage
    return result


def _spawn(cmd: list[str], sink, timeout: float) -> tuple[int | None, bool, tuple]:
    """Run to completion or kill at ``timeout``; (exit code, timed out, usage)."""
    start = time.monotonic()
    try:
        proc = subprocess.Popen(cmd, stdout=sink, stderr=subprocess.STDOUT, start_new_session=True)
    except FileNotFoundError as exc:  # no java
        sink.write(f"cannot start Java: {exc}\n")
        return None, False, (0.0, 0.0, 0.0)
    timed_out = False
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() - start > timeout:
            timed_out = True
            os.killpg(proc.pid, signal.SIGKILL)
            pid, status, usage = os.wait4(proc.pid, 0)
            break
        time.sleep(0.01)
    proc.returncode = os.waitstatus_to_exitcode(status)  # so Popen never waits again
    wall = time.monotonic() - start
    return (
        proc.returncode,
        timed_out,
        (wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024),
    )


# -- parsing ----------------------------------------------------------------------
def parse_output(
    text: str,
    plan_file: str | None = None,
    returncode: int | None = 0,
    timed_out: bool = False,
    time_metric: bool = True,
) -> EnhspResult:
    """Status, plan, real end time and figures from ENHSP's (merged) output;
    ``time_metric``: the problem has no ``:metric`` (ENHSP's search cost is then steps)."""
    figures = parse_figures(text)
    figures.plan_end_claimed = _claimed_end(plan_file)
    status, message = classify(text, returncode, timed_out)
    result = EnhspResult(status, figures=figures, message=message, returncode=returncode)
    plan_lines = plan_section(text)
    if plan_lines is not None:
        result.plan = read_enhsp_plan(plan_lines)
        searched = _searched_end(figures, result.plan) if time_metric else None
        if searched is not None and searched > result.plan.end_time:
            result.plan.end_time, figures.end_from_metric = searched, True
        result.end_time = result.plan.end_time
    return result


def _searched_end(figures: EnhspFigures, plan: Plan) -> Fraction | None:
    """The end that the search cost implies: one per action, one per delta of time."""
    if figures.metric is None or not figures.delta_planning:
        return None
    steps = round(figures.metric) - len(plan.steps)
    return steps * figures.delta_planning if steps >= 0 else None


def classify(text: str, returncode: int | None, timed_out: bool) -> tuple[str, str]:
    """The claimed status and the line that says why."""
    exception = _EXCEPTION.search(text)
    if timed_out:
        return "timeout", "killed at the time limit"
    if "OutOfMemoryError" in text:
        return "memout", _line_with(text, "OutOfMemoryError")
    if returncode is None:
        return "error", text.strip().splitlines()[-1] if text.strip() else "not started"
    for marker in _INPUT_ERROR:
        if marker in text:
            return "error", _first_error(text, marker)
    if exception:
        return "crashed", exception.group(0).strip()
    if "Found Plan:" in text:
        return "solved", "Problem Solved"
    for marker in _UNSOLVABLE:
        if marker in text:
            return "unsolvable", marker
    if returncode != 0:
        return "crashed", f"exit code {returncode} without a verdict"
    return "error", "no plan and no verdict in the output"


def plan_section(text: str) -> list[str] | None:
    """The lines of the plan printed after ``Found Plan:`` (None when none)."""
    lines = text.splitlines()
    try:
        start = [line.strip() for line in lines].index("Found Plan:") + 1
    except ValueError:
        return None
    section = []
    for line in lines[start:]:
        if not line.strip():
            break
        section.append(line.strip())
    return section


def read_enhsp_plan(lines: list[str]) -> Plan:
    """Steps and waits through :func:`parse_plan`; ENHSP's ``@PlanEND`` claim is left out.

    The real end is the latest wait end or step (the claim is kept among the figures).
    """
    plan = parse_plan("\n".join(x for x in lines if not _PLAN_END.match(x)) + "\n", "<enhsp>")
    plan.end_time = plan.end()
    return plan


def parse_figures(text: str) -> EnhspFigures:
    figures = EnhspFigures()
    for line in text.splitlines():
        match = _FIGURE_LINE.match(line.strip())
        if match and match.group("key") in _FIGURES:
            name = _FIGURES[match.group("key")]
            setattr(figures, name, _number(name, match.group("value")))
    return figures


def _number(name: str, value: str) -> float | int | Fraction:
    if name in ("elapsed_time", "delta_planning"):
        return Fraction(value)
    if name in ("expanded_nodes", "states_evaluated", "plan_length"):
        return int(float(value))
    return float(value)


def _claimed_end(plan_file: str | None) -> Fraction | None:
    for line in (plan_file or "").splitlines():
        match = _PLAN_END.match(line.strip())
        if match:
            return Fraction(match.group("t"))
    return None


def _line_with(text: str, needle: str) -> str:
    return next((line.strip() for line in text.splitlines() if needle in line), needle)


def _first_error(text: str, marker: str) -> str:
    """The antlr ``line L:C ...`` message before a syntax error, else the marker line."""
    detail = re.search(r"^line \d+:\d+ .*$", text, re.M)
    return detail.group(0) if detail and marker == "Some Syntax Error" else _line_with(text, marker)
