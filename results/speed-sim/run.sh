# The study of this folder, as run on 2026-12-15 (session 23). OLD and NEW are clean
# clones (each with its own .venv, `pip install -e '.[bench,val]'`) at 11c207e and at the
# commit named in the results' names (44f6140 for rounds 1-2, 743580d for rounds 3-4);
# OUT receives the raw data. One thing at a time on the machine.
OLD=${OLD:-/work/race3} NEW=${NEW:-/work/race4} NEWC=${NEWC:-743580d} OUT=${OUT:-.}
HERE=$(cd "$(dirname "$0")" && pwd)
for round in 1 2; do  # the race on our 40 NoG/MCU problems of 12 links, the two in turn
  for side in "$OLD:11c207e" "$NEW:$NEWC"; do
    (cd "${side%%:*}" && .venv/bin/smtplan-amao bench instances --planner smtplan:agenda-widen,agenda-seed \
      --where links=12 --where gravity=nog,mcu --no-val --cpu-limit 60 --memory-limit 8192 \
      --wall-limit 130 --jobs 1 --quiet --results "$OUT/n12-race-r$round-${side##*:}.jsonl")
  done
done
for round in 1 2 3; do  # one agenda in process on 8 median MCU problems, the two in turn
  for side in "$OLD:11c207e" "$NEW:$NEWC"; do
    for p in modified/mcu-0.5/n12-t4 modified/mcu-0.5/n12-t5 modified/mcu-0.1/n12-t5 \
        original/mcu-0.1/n12-t5 original/mcu-0.1/n12-t4 original/mcu-0.5/n12-t3 \
        modified/mcu-1/n12-t2 original/mcu-1/n12-t5; do
      case $p in *original*) dom=domains/mcu-original.pddl ;; *) dom=domains/mcu-modified.pddl ;; esac
      (cd "${side%%:*}" && echo -n "$round ${side##*:} " && .venv/bin/python \
        "$HERE/../speed-memo/plan_cpu.py" $dom instances/problems/$p.pddl agenda-widen 60) >> "$OUT/plan-cpu.txt"
    done
  done
done
