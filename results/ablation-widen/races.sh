cd /work/race2
O=/work/race2-out/widen
for round in 1 2; do
for P in agenda,agenda-seed agenda-widen,agenda-widen-seed agenda-widen,agenda-seed; do
  .venv/bin/smtplan-amao bench instances --planner smtplan:$P --where links=12 --where gravity=nog,mcu --no-val --cpu-limit 60 --memory-limit 8192 --wall-limit 130 --jobs 1 --quiet --results $O/race-$P-r$round-d19d43b.jsonl
done; done
