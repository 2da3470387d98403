"""Run one command under a CPU-time and memory limit and measure it.

The limits are set by a tiny launcher (``python -m smtplan_amao.bench_spawn CPU MB
AS -- CMD...``) that calls ``resource.setrlimit`` and then ``exec``s the command, so
no ``preexec_fn`` runs in a threaded parent (Dask workers are threads):

* ``RLIMIT_CPU``: soft at the limit (SIGXCPU), hard two seconds later (SIGKILL);
* ``RLIMIT_AS`` at the memory limit, unless the command is a JVM (which reserves
  far more address space than it uses; its heap is capped by ``-Xmx`` instead);
* a watchdog in the parent polls the resident memory of the process tree and kills
  the process group above the memory limit, and kills it after the wall-clock limit
  (a planner that sleeps or waits uses no CPU time).

CPU time and peak memory come from ``os.wait4`` (the process and the descendants it
waited for) and from the watchdog's samples of the whole tree, whichever is larger: a
planner killed at the wall-clock limit has not waited for its portfolio's members, whose
CPU time only the samples saw (up to the last one, at most 0.2 s before).
"""

from __future__ import annotations

import math
import os
import resource
import select
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

MEMORY_MARKERS = ("MemoryError", "OutOfMemoryError", "std::bad_alloc", "out of memory")
_TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100  # of /proc/PID/stat


@dataclass(frozen=True)
class Limits:
    cpu_s: float = 300.0
    memory_mb: int = 8192
    wall_s: float | None = None  # None: 2 x CPU + 10 s

    def wall(self) -> float:
        return self.wall_s if self.wall_s is not None else 2.0 * self.cpu_s + 10.0


@dataclass
class Finished:
    returncode: int | None  # negative: killed by that signal; None: not started
    wall_s: float
    cpu_s: float
    peak_mb: float
    out_of_time: bool  # CPU limit reached or killed at the wall-clock limit
    out_of_memory: bool  # killed by the watchdog above the memory limit
    stdout: str
    stderr: str


def launcher(cmd: list[str], limits: Limits, address_space: bool) -> list[str]:
    cpu = str(max(1, math.ceil(limits.cpu_s)))
    flag = "1" if address_space else "0"
    return [
        sys.executable,
        "-m",
        "smtplan_amao.bench_spawn",
        cpu,
        str(limits.memory_mb),
        flag,
        "--",
        *cmd,
    ]


def spawn(cmd: list[str], limits: Limits, workdir: Path, address_space: bool = True) -> Finished:
    """Run ``cmd`` in ``workdir`` (stdout.txt, stderr.txt there) under ``limits``."""
    import subprocess

    out, err = workdir / "stdout.txt", workdir / "stderr.txt"
    start = time.monotonic()
    with out.open("w") as so, err.open("w") as se:
        try:
            proc = subprocess.Popen(
                launcher(cmd, limits, address_space),
                stdout=so,
                stderr=se,
                cwd=workdir,
                start_new_session=True,
            )
        except OSError as exc:
            se.write(f"cannot start: {exc}\n")
            return Finished(None, 0.0, 0.0, 0.0, False, False, "", str(exc))
        status, usage, watched = _watch(proc.pid, limits, start)
        proc.returncode = os.waitstatus_to_exitcode(status)  # Popen must not wait again
    waited = usage.ru_utime + usage.ru_stime
    code = proc.returncode
    # the limit binds each process (a portfolio's members each have all of it): the
    # planner's own time decides whether it ran out, the tree's is what it used
    over_cpu = waited >= limits.cpu_s * 0.99 or code in (-signal.SIGXCPU,)
    return Finished(
        code,
        time.monotonic() - start,
        max(waited, watched.tree_cpu_s),
        max(usage.ru_maxrss / 1024, watched.peak_mb),
        watched.wall_killed or (over_cpu and code != 0),
        watched.memory_killed,
        _read(out),
        _read(err),
    )


@dataclass
class _Watched:
    peak_mb: float = 0.0
    tree_cpu_s: float = 0.0  # the process tree's CPU time at the last sample
    wall_killed: bool = False
    memory_killed: bool = False


def _watch(pid: int, limits: Limits, start: float) -> tuple[int, resource.struct_rusage, _Watched]:
    watched, pause = _Watched(), 0.01
    exited = _exit_signal(pid)
    try:
        while True:
            done, status, usage = os.wait4(pid, os.WNOHANG)
            if done:
                return status, usage, watched
            rss, cpu = tree_usage(pid)
            watched.peak_mb = max(watched.peak_mb, rss)
            watched.tree_cpu_s = max(watched.tree_cpu_s, cpu)
            if rss > limits.memory_mb:
                watched.memory_killed = True
            elif time.monotonic() - start > limits.wall():
                watched.wall_killed = True
            if watched.memory_killed or watched.wall_killed:
                _kill_group(pid)
                _, status, usage = os.wait4(pid, 0)
                return status, usage, watched
            exited(pause)
            pause = min(0.2, pause * 1.5)
    except BaseException:  # the study is interrupted (Ctrl-C, SIGTERM): the planner too
        _kill_group(pid)
        os.wait4(pid, 0)
        raise
    finally:
        exited(None)


def _exit_signal(pid: int) -> Callable[[float | None], None]:
    """``wait(seconds)``: sleep that long or until ``pid`` exits (a Linux pidfd), so the
    wall time is read when the planner ends, not at the next memory sample (up to
    0.2 s later); ``wait(None)`` releases the descriptor."""
    try:
        fd = os.pidfd_open(pid)
    except (AttributeError, OSError):  # not Linux, or an old kernel: plain sleeps
        return lambda seconds: None if seconds is None else time.sleep(seconds)

    def wait(seconds: float | None) -> None:
        nonlocal fd
        if seconds is None:
            if fd >= 0:
                os.close(fd)
                fd = -1
        elif fd >= 0:
            select.select([fd], [], [], seconds)

    return wait


def tree_usage(pid: int) -> tuple[float, float]:
    """Resident memory (MB) and CPU time (s) of ``pid`` and all its descendants (0 if
    gone): each process's own time and that of the children it has reaped, so every
    process, alive or reaped by one that is, is counted once."""
    rss_kb, ticks, todo, seen = 0, 0, [pid], set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        rss_kb += _rss_kb(p)
        ticks += _cpu_ticks(p)
        todo += _children(p)
    return rss_kb / 1024, ticks / _TICKS


def _cpu_ticks(pid: int) -> int:
    """utime + stime + cutime + cstime of ``pid`` (``/proc/PID/stat``), 0 if gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
        fields = text[text.rindex(")") + 2 :].split()  # after the name, which may hold spaces
        return sum(int(v) for v in fields[11:15])
    except (OSError, ValueError):
        return 0


def _rss_kb(pid: int) -> int:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except (OSError, ValueError):
        pass
    return 0


def _children(pid: int) -> list[int]:
    found: list[int] = []
    try:
        for task in Path(f"/proc/{pid}/task").iterdir():
            found += [int(c) for c in (task / "children").read_text().split()]
    except (OSError, ValueError):
        pass
    return found


def _kill_group(pid: int) -> None:
    try:
        os.killpg(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _read(path: Path, limit: int = 2_000_000) -> str:
    with path.open(encoding="utf-8", errors="replace") as handle:
        return handle.read(limit)


def _exec(argv: list[str]) -> None:
    """The launcher: set the limits, then become the command."""
    cpu, memory_mb, address_space, sep, *cmd = argv
    if sep != "--" or not cmd:
        sys.exit("usage: python -m smtplan_amao.bench_spawn CPU MB AS -- CMD...")
    resource.setrlimit(resource.RLIMIT_CPU, (int(cpu), int(cpu) + 2))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    if address_space == "1":
        limit = int(memory_mb) * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        os.execvp(cmd[0], cmd)
    except OSError as exc:
        sys.exit(f"cannot start {cmd[0]}: {exc}")


if __name__ == "__main__":
    _exec(sys.argv[1:])
