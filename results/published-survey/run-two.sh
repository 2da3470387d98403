#!/usr/bin/env bash
# run-two.sh CLONE FILES OUT: each pair planned twice in turn, the default (no
# --encoding: the race) and --encoding default (the complete search), 30 s each
set -u
clone=$1; files=$2; out=$3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"; : > "$out/exitcodes.tsv"
while IFS=$'\t' read -r fam name dom prob; do
  for label in race default; do
    if [ "$label" = race ]; then extra=(); else extra=(--encoding default); fi
    log="$out/${label}__${fam}__${name}.log"
    start=$(date +%s.%N)
    (cd "$files/.." && timeout 60 "$clone/.venv/bin/smtplan-amao" plan "$dom" "$prob" --time-limit 30 "${extra[@]}") \
      > "$log" 2>&1 < /dev/null
    rc=$?
    end=$(date +%s.%N)
    echo "exit code: $rc" >> "$log"
    printf '%s\t%s\t%s\t%s\t%.2f\n' "$label" "$fam" "$name" "$rc" "$(echo "$end - $start" | bc)" >> "$out/exitcodes.tsv"
  done
done < "$here/pairs.tsv"
