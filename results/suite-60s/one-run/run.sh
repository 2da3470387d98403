#!/bin/bash
# One run of both planners over the 480-problem suite (issue 4, study 1); the same command resumes.
cd /tmp/study-one
.venv/bin/smtplan-amao bench instances --planner smtplan:default --planner enhsp-0.15:default \
  --no-val --cpu-limit 60 --memory-limit 8192 --wall-limit 130 --validate-timeout 300 --jobs 2 --quiet \
  --results grid/one-run.jsonl
