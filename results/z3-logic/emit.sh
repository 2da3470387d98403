#!/bin/bash
cd /work/main/instances
B=/work/main/.venv/bin/smtplan-amao
e() { d=$1; p=$2; n=$3; tag=$4; rm -rf /tmp/lra/$tag; $B plan $d $p --bound-min $n --bound-max $n --time-limit 6 --emit-smt2 /tmp/lra/$tag >/dev/null 2>&1; }
e ../domains/mcu-modified.pddl problems/modified/mcu-0.1/n10-t1.pddl 3 m01-n10t1-b3
e ../domains/mcu-modified.pddl problems/modified/mcu-0.1/n10-t1.pddl 2 m01-n10t1-b2
e ../domains/mcu-modified.pddl problems/modified/mcu-0.5/n10-t5.pddl 3 m05-n10t5-b3
e ../domains/mcu-modified.pddl problems/modified/mcu-1/n10-t1.pddl 3 m1-n10t1-b3
e ../domains/mcu-original.pddl problems/original/mcu-0.1/n10-t1.pddl 3 o01-n10t1-b3
e ../domains/mcu-original.pddl problems/original/mcu-1/n10-t5.pddl 3 o1-n10t5-b3
e ../domains/nog-modified.pddl problems/modified/nog/n12-t1.pddl 4 nog-n12t1-b4
e ../domains/nog-modified.pddl problems/modified/nog/n12-t1.pddl 3 nog-n12t1-b3
