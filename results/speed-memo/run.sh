# The study of this folder, as run on 2026-12-15 (session 22). OLD and NEW are clean
# clones (each with its own .venv) at 54f4099 and 11c207e; OUT receives the raw data.
OLD=${OLD:-/work/race2} NEW=${NEW:-/work/race3} OUT=${OUT:-.}
HERE=$(cd "$(dirname "$0")" && pwd)
P=agenda-widen,agenda-seed
for round in 1 2; do  # the race on our 40 NoG/MCU problems of 12 links, the two in turn
  for side in "$OLD:54f4099" "$NEW:11c207e"; do
    (cd "${side%%:*}" && .venv/bin/smtplan-amao bench instances --planner smtplan:$P \
      --where links=12 --where gravity=nog,mcu --no-val --cpu-limit 60 --memory-limit 8192 \
      --wall-limit 130 --jobs 1 --quiet --results "$OUT/n12-race-r$round-${side##*:}.jsonl")
  done
done
for rep in 1 2; do  # one agenda in process, the same problems, the two in turn
  for p in modified/mcu-0.5/n12-t4 modified/mcu-0.1/n12-t5 original/mcu-0.1/n12-t4 \
      original/mcu-0.5/n12-t3 scaling:modified/mcu-0.5/n24-t3 scaling:modified/mcu-0.5/n24-t4; do
    case $p in scaling:*) file=instances/scaling/problems/${p#scaling:}.pddl; limit=120 ;;
      *) file=instances/problems/$p.pddl; limit=60 ;; esac
    case $p in *original*) dom=domains/mcu-original.pddl ;; *) dom=domains/mcu-modified.pddl ;; esac
    for side in "$OLD:54f4099" "$NEW:11c207e"; do
      (cd "${side%%:*}" && echo -n "${side##*:} " && \
        .venv/bin/python "$HERE/plan_cpu.py" $dom $file agenda-widen $limit) >> "$OUT/plan-cpu.log"
    done
  done
done
for side in "$OLD:54f4099" "$NEW:11c207e"; do  # a 32-link MCU problem profiled for 45 s
  (cd "${side%%:*}" && .venv/bin/python "$HERE/profile_plan.py" domains/mcu-modified.pddl \
    instances/scaling/problems/modified/mcu-0.5/n32-t4.pddl agenda-widen cumulative 45 \
    "$OUT/profile-n32-t4-${side##*:}.prof" > "$OUT/profile-n32-t4-${side##*:}.txt" 2>&1)
done
