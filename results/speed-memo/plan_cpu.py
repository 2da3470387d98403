"""CPU time of one planning run in process (one preset, no race), as a JSON line.

    python plan_cpu.py DOMAIN PROBLEM PRESET SECONDS

Run from a clone's own environment, so that its code is the one measured.
"""

import json
import sys
import time

from smtplan_amao.encoding_config import presets
from smtplan_amao.pipeline import load_task
from smtplan_amao.planner import plan_task

domain, problem, preset, seconds = sys.argv[1:5]
start = time.process_time()
out = plan_task(load_task(domain, problem), presets()[preset], time_limit=float(seconds))
row = {
    "problem": problem,
    "status": out.status,
    "cpu": round(time.process_time() - start, 3),
    "plan": str(out.plan.steps[-1].time) if out.plan else None,  # its last step
    "searches": out.reason,
}
print(json.dumps(row), flush=True)
