"""One emitted bound through z3's Python API, the goal literal as an assumption (as the
planner asks): our preprocessing solver against z3's QF_LRA logic and tactic."""

import sys
import time

import z3

variant = sys.argv[1]
ctx = z3.Context()
text = open("/tmp/smt12/bound-003.smt2").read()
i = text.rindex("(assert\n end.3)")
text = text[:i] + text[i:].replace("(assert\n end.3)", "")
fs = z3.parse_smt2_string(text.replace("(check-sat)", ""), ctx=ctx)
end = z3.Bool("end.3", ctx)
P = ("simplify", "propagate-values", "solve-eqs")
if variant == "pre":
    s = z3.Then(*P, "smt", ctx=ctx).solver()
elif variant == "qflra-logic":
    s = z3.SolverFor("QF_LRA", ctx=ctx)
elif variant == "qflra-tactic":
    s = z3.Tactic("qflra", ctx=ctx).solver()
elif variant == "pre-qflra":
    s = z3.Then(*P, "qflra", ctx=ctx).solver()
s.set("timeout", 180000)
s.add(fs)
t = time.time()
r = s.check(end)
print(variant, r, round(time.time() - t, 1), flush=True)
