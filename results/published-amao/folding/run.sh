#!/bin/bash
# The paper's Modified MCUA problems, instances 1-5 (80), both planners in one run, clone at c00452e
cd /tmp/study-fold
.venv/bin/smtplan-amao bench /tmp/amao-pub --planner smtplan:default --planner enhsp-0.10:default \
  --where formulation=modified --where gravity=mcua --no-val --cpu-limit 60 --memory-limit 8192 \
  --wall-limit 130 --jobs 1 --quiet --results out/modified-mcua.jsonl
