"""bench / report / ablate: studies end to end, resuming, failing planners, Dask, ENHSP."""

from __future__ import annotations

import json
import shutil
import sys
import time
from pathlib import Path

import pytest

from smtplan_amao.bench_runs import check_planner, execute, parse_planner
from smtplan_amao.bench_spawn import Limits
from smtplan_amao.bench_study import Study, load_suite, read_records, run_study
from smtplan_amao.cli import main

PY = sys.executable
SCRIPTS = {
    # copies the generator's witness (a valid plan) to the plan file
    "witness.py": (
        "import sys, pathlib\n"
        "problem, plan = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])\n"
        "suite = problem.parents[3]\n"
        "witness = suite / 'witnesses' / problem.parent.name / (problem.stem + '.plan')\n"
        "plan.write_text(witness.read_text())\n"
    ),
    # claims a plan cut short after its first step
    "short.py": (
        "import sys, pathlib\n"
        "problem, plan = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])\n"
        "suite = problem.parents[3]\n"
        "witness = suite / 'witnesses' / problem.parent.name / (problem.stem + '.plan')\n"
        "plan.write_text(witness.read_text().splitlines()[0] + '\\n; end 1\\n')\n"
    ),
    "crash.py": "import sys\nsys.stderr.write('boom: segfault simulated\\n')\nsys.exit(3)\n",
    "hang.py": "import time\ntime.sleep(60)\n",
    "spin.py": "while True:\n    pass\n",
    "hog.py": "blocks = [bytearray(50 * 2**20) for _ in range(40)]\n",
    "noplan.py": "print('no plan found')\n",
}


@pytest.fixture(scope="module")
def suite(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Four NoG problems (3 links, two tasks, both formulations) with witnesses."""
    out = tmp_path_factory.mktemp("suite")
    args = [
        "generate",
        "--out",
        str(out),
        "--links",
        "3",
        "--tasks",
        "2",
        "--mcu",
        "",
        "--mcua",
        "",
    ]
    assert main(args) == 0
    for name, text in SCRIPTS.items():
        (out / name).write_text(text)
    return out


def cmd(suite: Path, script: str) -> str:
    return f"cmd:{PY} {suite / script} {{problem}} {{plan}}"


def test_parse_planner_names() -> None:
    assert parse_planner("smtplan:no-cone").config == "no-cone"
    assert parse_planner("smtplan").config == "default"
    assert parse_planner("smtplan").backend == ""  # the preset's, else z3
    spec = parse_planner("smtplan@yices:no-cone")
    assert (spec.kind, spec.backend, spec.config) == ("smtplan", "yices", "no-cone")
    assert "unknown backend" in (check_planner(parse_planner("smtplan@cvc9:default")) or "")
    spec = parse_planner("enhsp-0.10:gbfs-hadd")
    assert (spec.kind, spec.jar, spec.config) == ("enhsp", "enhsp-0.10", "gbfs-hadd")
    assert parse_planner("enhsp:default").jar == "enhsp-0.15"
    spec = parse_planner("enhsp@/opt/x/enhsp.jar:opt-blind")
    assert (spec.jar, spec.config) == ("/opt/x/enhsp.jar", "opt-blind")
    with pytest.raises(ValueError):
        parse_planner("lpg:fast")
    with pytest.raises(ValueError):
        parse_planner("cmd:planner --no-placeholders")


def test_load_suite_reads_manifest_and_filters(suite: Path) -> None:
    problems = load_suite(suite)
    assert len(problems) == 4
    assert all(Path(p.domain).is_file() and Path(p.problem).is_file() for p in problems)
    modified = load_suite(suite / "manifest.csv", {"formulation": "modified", "task": "2"})
    assert [p.id for p in modified] == ["problems/modified/nog/n03-t2.pddl"]
    assert modified[0].params["links"] == 3


@pytest.mark.parametrize(
    ("script", "limits", "claimed"),
    [
        ("crash.py", Limits(10, 512), "crashed"),
        ("hang.py", Limits(10, 512, wall_s=1.5), "timeout"),
        ("spin.py", Limits(1, 512), "timeout"),
        ("hog.py", Limits(10, 400), "memout"),
        ("noplan.py", Limits(10, 512), "unsolvable"),
    ],
)
def test_failing_planner_is_recorded(suite: Path, script: str, limits: Limits, claimed: str):
    problem = load_suite(suite)[0]
    record = execute(cmd(suite, script), problem, limits, use_val=False)
    assert (record["claimed"], record["status"]) == (claimed, claimed), record["reason"]
    assert record["plan"] is None and record["wall_s"] < 15


def test_rejected_plan_counts_as_unsolved(suite: Path) -> None:
    problem = load_suite(suite)[0]
    record = execute(cmd(suite, "short.py"), problem, Limits(10, 1024), use_val=False)
    assert record["claimed"] == "solved" and record["status"] == "rejected"
    assert record["ours"]["verdict"] == "invalid" and "goal" in record["ours"]["reason"]


def test_study_end_to_end_with_report_and_plot(suite: Path, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib", reason="the plot needs the 'bench' extra (matplotlib)")
    results, out = tmp_path / "runs.jsonl", tmp_path / "report"
    args = [
        "bench",
        str(suite),
        "--planner",
        cmd(suite, "witness.py"),
        "--planner",
        cmd(suite, "short.py"),
        "--results",
        str(results),
        "--cpu-limit",
        "10",
        "--memory-limit",
        "1024",
        "--jobs",
        "2",
        "--quiet",
        "--report",
        str(out),
    ]
    assert main(args) == 0
    records = read_records(results)
    assert len(records) == 8 and len({r["key"] for r in records}) == 8
    witness = [r for r in records if "witness.py" in r["planner"]]
    assert all(r["status"] == "solved" and r["plan_length"] > 0 for r in witness)
    for field in ("cpu_s", "wall_s", "peak_mb", "makespan", "params", "ours", "val", "limits"):
        assert field in witness[0]
    text = (out / "report.md").read_text()
    assert "| Modified NoG |" in text and "3 links" in text and "100%" in text
    assert "claimed solved" in text and "Wilcoxon" in text
    assert (out / "par10.png").stat().st_size > 1000
    assert text.count("claimed solved |") >= 1  # the short plans are listed as disagreements
    assert "goal does not hold" in text
    meta = json.loads((tmp_path / "runs.jsonl.meta.json").read_text())
    import z3

    # the solver of record (its own version string against the distribution's)
    assert meta["versions"]["z3-solver"].startswith(z3.get_version_string())
    only = tmp_path / "task2"
    assert main(["report", str(results), "--out", str(only), "--where", "task=2"]) == 0
    assert "4 runs, 2 planners" in (only / "report.md").read_text()


def test_killed_study_resumes_without_repeating_or_losing(suite: Path, tmp_path: Path) -> None:
    results = tmp_path / "runs.jsonl"
    planners = [cmd(suite, "witness.py"), cmd(suite, "noplan.py")]
    study = Study(load_suite(suite), planners, results, Limits(10, 1024), use_val=False)

    def kill_after_three(record: dict) -> None:
        if len(read_records(results)) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(study, progress=kill_after_three)
    with results.open("a") as handle:  # a record cut short by the kill
        handle.write('{"key": "half a line')
    assert run_study(study) == 5
    lines = [json.loads(line) for line in results.read_text().splitlines() if line.endswith("}")]
    assert len(lines) == 8 and len({r["key"] for r in lines}) == 8
    assert run_study(study) == 0


def test_resuming_with_other_limits_is_refused(suite: Path, tmp_path: Path) -> None:
    base = [
        "bench",
        str(suite),
        "--planner",
        cmd(suite, "noplan.py"),
        "--results",
        str(tmp_path / "r.jsonl"),
        "--quiet",
        "--no-val",
        "--max-problems",
        "1",
    ]
    assert main([*base, "--cpu-limit", "10"]) == 0
    assert main([*base, "--cpu-limit", "20"]) == 30


def test_dask_local_cluster(suite: Path, tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed", reason="dask[distributed] not installed")
    study = Study(
        load_suite(suite)[:2],
        [cmd(suite, "witness.py")],
        tmp_path / "d.jsonl",
        Limits(10, 1024),
        use_val=False,
    )
    cluster = distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    )
    with cluster, distributed.Client(cluster) as client:
        assert run_study(study, scheduler=client) == 2
    assert all(r["status"] == "solved" for r in read_records(study.results))


def test_report_wilcoxon_and_ablation_on_made_up_records(tmp_path: Path) -> None:
    pytest.importorskip("scipy", reason="scipy not installed")
    from smtplan_amao.bench_ablate import ablation_text
    from smtplan_amao.bench_compare import wilcoxon_section

    records = []
    for task in range(1, 9):
        for form, cpu in (("original", 5.0 + task), ("modified", 1.0 + task / 10)):
            for preset, factor in (("default", 1), ("no-cone", 3)):
                params = {"formulation": form, "gravity": "nog", "links": 3, "task": task}
                size = 100 * factor
                records.append(
                    {
                        "key": f"{preset}{form}{task}",
                        "planner": f"smtplan:{preset}",
                        "problem": f"{form}/{task}",
                        "params": params,
                        "status": "solved",
                        "claimed": "solved",
                        "cpu_s": cpu * factor,
                        "limits": {"cpu_s": 60},
                        "bounds": [
                            {
                                "bound": 1,
                                "encode_s": 0.1,
                                "solve_s": 0.2,
                                "variables": size,
                                "assertions": 2 * size,
                            }
                        ],
                    }
                )
    text = wilcoxon_section(records)
    assert "Modified faster" in text and "0.0078" in text
    ablation = ablation_text(records)
    assert "cone_of_influence = False" in ablation and "PAR10 x3.00" in ablation
    assert "| 300 / 600 | 3.00 |" in ablation


def test_smtplan_planner_in_a_study(suite: Path) -> None:
    problem = load_suite(suite, {"formulation": "modified", "task": "1"})[0]
    record = execute("smtplan:default", problem, Limits(60, 2048), use_val=False)
    assert record["status"] == "solved", record["reason"]
    assert record["bound"] >= 1 and record["bounds"][-1]["result"] == "sat"
    assert record["switches"]["actions_per_happening"] == 2  # the preset as it ran


def test_ablation_describes_presets_as_the_study_recorded_them() -> None:
    """A preset changed after the study (the default gained a switch) must not change
    what an old study's report says the ablated switch was."""
    from smtplan_amao.bench_ablate import ablation_text, switches

    today = switches("default")
    then = today | {"wrap_in_interval": False}
    records = [
        {
            "key": f"{preset}|p",
            "planner": f"smtplan:{preset}",
            "kind": "smtplan",
            "problem": "p",
            "params": {},
            "status": "solved",
            "cpu_s": 1.0,
            "limits": {"cpu_s": 60},
            "switches": recorded,
        }
        for preset, recorded in (("default", then), ("wrap-in-interval", today))
    ]
    text = ablation_text(records)
    assert "| `wrap-in-interval` | wrap_in_interval = True |" in text
    del records[0]["switches"], records[1]["switches"]  # older studies: today's presets
    assert "| `wrap-in-interval` | (none) |" in ablation_text(records)


def test_smtplan_is_stopped_by_the_cpu_limit_not_a_shorter_wall_deadline() -> None:
    """Our planner gets the study's wall limit as its own deadline, so on a busy machine
    it is the CPU limit that ends it, as it ends every other planner (the planner ends
    its search just before, ``lifetime.CPU_MARGIN_S``, with the out-of-time exit)."""
    from smtplan_amao.bench_study import Problem
    from smtplan_amao.lifetime import CPU_MARGIN_S

    root = Path(__file__).resolve().parent.parent
    problem = Problem(
        "n12-t1",
        str(root / "instances/problems/modified/mcu-0.5/n12-t1.pddl"),
        str(root / "domains/mcu-modified.pddl"),
        {},
    )
    record = execute("smtplan:default", problem, Limits(3, 2048, wall_s=60), use_val=False)
    assert record["status"] == "timeout", record["reason"]
    assert 3 - CPU_MARGIN_S - 0.5 <= record["cpu_s"] < 10  # not the wall's 60 s
    # the bounds finished before the limit ended the run are kept (read from -v)
    assert record["bounds"] and record["bounds"][0]["bound"] == 0


def test_bounds_are_read_from_the_planners_log() -> None:
    from smtplan_amao.bench_plan_runs import bounds_from_log

    log = (
        "warning: x\nbound 0: unsat (encode 0.481s, solve 0.014s, 1343 variables, "
        "2770 assertions)\nbound 1: unknown (encode 0.5s, solve 2.0s)\ntime plan: 3s\n"
    )
    assert bounds_from_log(log) == [
        {
            "bound": 0,
            "result": "unsat",
            "encode_s": 0.481,
            "solve_s": 0.014,
            "variables": 1343,
            "assertions": 2770,
        },
        {
            "bound": 1,
            "result": "unknown",
            "encode_s": 0.5,
            "solve_s": 2.0,
            "variables": None,
            "assertions": None,
        },
    ]


@pytest.mark.skipif(shutil.which("java") is None, reason="ENHSP needs Java: no java on PATH")
@pytest.mark.parametrize("jar", ["enhsp-0.10", "enhsp-0.15"])
def test_enhsp_in_a_study(suite: Path, jar: str) -> None:
    from smtplan_amao.bench_runs import check_planner

    why = check_planner(parse_planner(f"{jar}:default"))
    if why:
        pytest.skip(why)
    problem = load_suite(suite, {"formulation": "modified", "task": "1"})[0]
    record = execute(f"{jar}:default", problem, Limits(60, 1024), use_val=False)
    assert record["claimed"] in ("solved", "unsolvable", "timeout"), record["reason"]
    if record["claimed"] == "solved":
        assert record["ours"]["verdict"] in ("valid", "invalid")
        assert record["figures"]["expanded_nodes"] is not None


def test_report_compares_planners_on_common_problems_only(tmp_path: Path) -> None:
    from smtplan_amao.bench_report import common_problems

    def run(planner: str, problem: str) -> dict:
        return {"planner": planner, "problem": problem, "status": "solved", "cpu_s": 1.0}

    records = [run("a", "p1"), run("a", "p2"), run("b", "p2"), run("b", "p3")]
    kept, dropped = common_problems(records)
    assert [(r["planner"], r["problem"]) for r in kept] == [("a", "p2"), ("b", "p2")]
    assert dropped == 2


def test_where_accepts_alternatives(suite: Path) -> None:
    one = load_suite(suite, {"task": "1"})
    both = load_suite(suite, {"task": "1,2"})
    assert one and {str(p.params["task"]) for p in both} == {"1", "2"}
    assert len(both) > len(one) and all(p in both for p in one)


def test_report_renames_a_planner_across_studies(tmp_path: Path) -> None:
    """One planner named differently in two studies (a preset renamed between them) is
    reported as one with --rename; without it the studies share no problem."""
    from smtplan_amao.cli import main

    def run(planner: str, task: int) -> str:
        params = {"formulation": "modified", "gravity": "nog", "links": 3, "task": task}
        record = {
            "key": f"{planner}{task}",
            "planner": planner,
            "problem": f"p{task}",
            "params": params,
            "status": "solved",
            "claimed": "solved",
            "cpu_s": 1.0,
            "limits": {"cpu_s": 60},
            "plan_length": 2,
            "makespan": "1.000",
            "makespan_float": 1.0,
        }
        return json.dumps(record) + "\n"

    first, second, peer = tmp_path / "a.jsonl", tmp_path / "b.jsonl", tmp_path / "c.jsonl"
    first.write_text(run("smtplan:old", 1))
    second.write_text(run("smtplan:new", 2))
    peer.write_text(run("enhsp-0.10:default", 1) + run("enhsp-0.10:default", 2))
    files = [str(first), str(second), str(peer)]
    assert main(["report", *files, "--out", str(tmp_path / "r0")]) == 30
    out = tmp_path / "r"
    assert main(["report", *files, "--rename", "smtplan:old=smtplan:new", "--out", str(out)]) == 0
    text = (out / "report.md").read_text()
    assert "| `smtplan:new` | 2 |" in text and "smtplan:old" not in text


def test_a_portfolio_of_presets_is_a_planner_with_each_members_switches() -> None:
    from smtplan_amao.bench_ablate import switches
    from smtplan_amao.bench_runs import check_planner

    assert check_planner(parse_planner("smtplan:bounds-even,bounds-odd")) is None
    assert "nosuch" in check_planner(parse_planner("smtplan:default,nosuch"))
    members = switches("bounds-even,bounds-odd")["portfolio"]
    assert (
        members["bounds-odd"]["bound_offset"] == 1 and members["bounds-even"]["bound_offset"] == 0
    )


def _tree(pid: int) -> set[int]:
    from smtplan_amao.bench_spawn import _children

    found, todo = set(), [pid]
    while todo:
        p = todo.pop()
        if p not in found:
            found.add(p)
            todo += _children(p)
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_terminated_study_leaves_no_planner_running(tmp_path: Path, jobs: int) -> None:
    import signal
    import subprocess
    import time

    root = Path(__file__).resolve().parent.parent
    study = subprocess.Popen(
        [sys.executable, "-m", "smtplan_amao.cli", "bench", str(root / "instances")]
        + ["--planner", "smtplan:default", "--where", "links=12", "--where", "gravity=nog"]
        + ["--where", "task=3", "--cpu-limit", "120", "--jobs", str(jobs), "--no-val"]
        + ["--quiet", "--results", str(tmp_path / "runs.jsonl")],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # until a planner runs (12 links, task 3: long)
        tree = _tree(study.pid)
        planners = [p for p in tree if b"smtplan_amao.cli\x00plan" in _cmdline(p)]
        if len(planners) >= jobs:
            break
        time.sleep(0.2)
    assert planners, "no planner started"
    study.send_signal(signal.SIGTERM)
    study.wait(timeout=30)
    time.sleep(1)
    assert [p for p in tree if p != study.pid and _alive(p)] == []


def _cmdline(pid: int) -> bytes:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return b""


def test_the_watchdog_wakes_when_the_planner_exits() -> None:
    """The wall time is read at the planner's exit, not at the next memory sample."""
    import subprocess

    from smtplan_amao.bench_spawn import _exit_signal

    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    wait = _exit_signal(proc.pid)
    began = time.monotonic()
    wait(30.0)  # a sleep of 30 s unless the exit wakes it
    assert time.monotonic() - began < 10.0
    proc.wait()
    wait(None)
    wait(None)  # released once, then a no-op


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc")
def test_a_planner_killed_at_the_wall_limit_is_charged_its_childrens_cpu(tmp_path: Path) -> None:
    """A portfolio's members are not waited for when the bench kills the planner: their
    CPU time comes from the watchdog's samples of the tree, not from ``wait4``."""
    from smtplan_amao.bench_spawn import spawn

    burn = "import os, time\nif os.fork() == 0:\n    while True: pass\ntime.sleep(100)\n"
    done = spawn([sys.executable, "-c", burn], Limits(cpu_s=60, wall_s=2.5), tmp_path)
    assert done.out_of_time and done.returncode == -9
    assert 1.0 <= done.cpu_s <= 3.0  # the child's ~2 s at one core; the parent slept
