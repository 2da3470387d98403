#!/usr/bin/env bash
# default vs activity-rounds on the suite's 8-link problems, one core, resumable
cd "$(dirname "$0")/.."
.venv/bin/smtplan-amao ablate instances --preset default --preset activity-rounds --baseline default \
  --where links=8 --cpu-limit 60 --memory-limit 8192 --wall-limit 130 --jobs 1 --no-val --quiet \
  --results study/activity.jsonl --out study/out
