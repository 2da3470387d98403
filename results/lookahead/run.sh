#!/usr/bin/env bash
# default vs lookahead on the suite's 10-link problems, tasks 1-2; resumable (same command)
cd "$(dirname "$0")/.."
.venv/bin/smtplan-amao ablate instances --preset default --preset lookahead --baseline default \
  --where links=10 --where task=1,2 --cpu-limit 60 --memory-limit 8192 --wall-limit 130 \
  --jobs "${JOBS:-1}" --no-val --quiet --results study/lookahead.jsonl --out study/out
