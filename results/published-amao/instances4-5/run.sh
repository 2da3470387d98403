#!/bin/bash
# The paper's instances 4 and 5 (Modified MCUA already in ../folding), both planners in one run
cd /tmp/study-i45
B=".venv/bin/smtplan-amao bench /tmp/amao-pub --planner smtplan:default --planner enhsp-0.10:default --no-val --cpu-limit 60 --memory-limit 8192 --wall-limit 130 --jobs 2 --quiet --results out/instances4-5.jsonl"
$B --where task=4,5 --where formulation=original
$B --where task=4,5 --where formulation=modified --where gravity=nog,mcu
