"""cProfile of one planning run in process: where the time goes.

    python profile_plan.py DOMAIN PROBLEM PRESET SORT SECONDS OUT.prof

prints the outcome, the planner's phase timings and the 60 costliest functions by SORT
(``cumulative`` or ``tottime``), and writes the raw profile to OUT.prof.
"""

import cProfile
import pstats
import sys
import time

from smtplan_amao.encoding_config import presets
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task

domain, problem, preset, sort, seconds, out_path = sys.argv[1:7]
task = load_task(domain, problem)
profile = cProfile.Profile()
start = time.perf_counter()
profile.enable()
out = plan_task(task, presets()[preset], time_limit=float(seconds))
profile.disable()
print(out.status, time.perf_counter() - start, out.timings)
profile.dump_stats(out_path)
pstats.Stats(profile).sort_stats(sort).print_stats(60)
