#!/usr/bin/env bash
# default vs lookahead on the scaling suite's 16-link NoG problems; resumable
cd "$(dirname "$0")/.."
.venv/bin/smtplan-amao bench instances/scaling --planner smtplan:default --planner smtplan:lookahead \
  --where links=16 --where gravity=nog --cpu-limit 60 --memory-limit 8192 --wall-limit 130 \
  --jobs 2 --no-val --quiet --results study/lookahead-scaling.jsonl
