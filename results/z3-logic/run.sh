#!/bin/bash
# z3 CLI on each emitted bound: our default (preprocessing tactic, then smt) against z3's QF_LRA logic
cd /tmp/lra
Z=/work/main/.venv/bin/z3
for f in */bound-*.smt2; do
  sed 's/^(check-sat)$/(check-sat-using (then simplify propagate-values solve-eqs smt))/' $f > $f.pre
  (echo "(set-logic QF_LRA)"; cat $f) > $f.lra
  for v in pre lra; do
    s=$(date +%s.%N); out=$(timeout 150 $Z -T:120 $f.$v 2>&1 | tail -1); e=$(date +%s.%N)
    echo "$f $v $out $(echo "$e - $s" | bc)" >> results.txt
  done
done
