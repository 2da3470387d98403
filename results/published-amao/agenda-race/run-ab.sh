#!/usr/bin/env bash
# run-ab.sh OUT (run on 2026-12-15 as /work/scratch/s25/ab.sh): the paper's Original MCUA problems of 10 and 12 links, the old code (race5,
# 177f006) and the new (race6, 8d12dc6) in turn, plan without --encoding (the race), 60 s
set -u
out=$1; mkdir -p "$out"; : > "$out/runs.tsv"
cd /work/amao-pub
grep ',original,mcua,' manifest.csv | while IFS=, read -r prob dom form grav sg ag links task; do
  for label in old new; do
    if [ $label = old ]; then clone=/work/race5; else clone=/work/race6; fi
    tag=$(echo "$prob" | tr / _)
    /usr/bin/time -f "%e %U %S" -o "$out/$label-$tag.time" timeout 100 "$clone/.venv/bin/smtplan-amao" plan "$dom" "$prob" --time-limit 60 --format json > "$out/$label-$tag.json" 2> "$out/$label-$tag.err" < /dev/null
    rc=$?
    printf '%s\t%s\t%s\t%s\t%s\n' "$label" "$prob" "$links" "$rc" "$(tail -1 "$out/$label-$tag.time")" >> "$out/runs.tsv"
  done
done
