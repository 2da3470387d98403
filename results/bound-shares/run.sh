#!/bin/bash
# the bound-share portfolio against the default on 10- and 12-link NoG and MCU 0.5 (tasks 1-2), one run at a time
cd /tmp/study-bshare
.venv/bin/smtplan-amao bench instances --planner smtplan:default --planner smtplan:bounds-even,bounds-odd \
  --where links=10,12 --where task=1,2 --where gravity=nog,mcu --where speed_g=,0.5 \
  --no-val --cpu-limit 60 --memory-limit 8192 --wall-limit 70 --jobs 1 --quiet --results out/bound-shares.jsonl
