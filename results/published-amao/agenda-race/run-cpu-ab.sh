#!/usr/bin/env bash
# A/B in turn: each of the paper's 15 Original MCU problems of 12 links, planned by two
# clean clones under the bench's limits (ulimit -t 60, wall deadline 130 s).
# usage: run-cpu-ab.sh CLONE_A CLONE_B OUT   (AMAO: the folder of the paper's files)
# runs.tsv: clone, gravity level, instance, exit code, wall s
set -u
mkdir -p "${3:?out folder}"
A=${1:?clone A}; B=${2:?clone B}; OUT=${3:?out folder}/runs.tsv
dom=${AMAO:-/work/amao-pub}/encodings/original/MCU/baxter.pddl
: > $OUT
for g in g01 g05 g1; do for i in 1 2 3 4 5; do
  p=${AMAO:-/work/amao-pub}/problems/original/MCU/$g/P12_i$i
  for c in A B; do
    dir=${!c}
    s=$(date +%s.%N)
    ( ulimit -t 60; timeout -s KILL 135 $dir/.venv/bin/smtplan-amao plan $dom $p --time-limit 130 > ${3}/$c-$g-$i.out 2>&1 )
    rc=$?
    e=$(date +%s.%N)
    printf '%s\t%s\t%s\t%s\t%.1f\n' $c $g $i $rc $(echo "$e - $s" | bc) >> $OUT
  done
done; done
