#!/bin/bash
# Time the same `x y z r` packing in frostrock, YADE and LAMMPS, 1 and 2 threads/ranks.
# usage: bench/peers/run.sh PACKING [STEPS=2000]
# env:   FROSTROCK (default: frostrock on PATH, else target/release/frostrock),
#        LMP (default lmp), YADE (default yade), WORK (default a fresh mktemp dir)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
packing=$(realpath "$1")
steps=${2:-2000}
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
fr=${FROSTROCK:-$(command -v frostrock || echo "$here/../../target/release/frostrock")}
source "$here/lammps.sh"
yade=${YADE:-yade}
echo "packing $packing, $steps steps, work dir $work"

# frostrock (its time step is used by the peers too); one run, as each peer
# gets one, so that the rows compare like with like
for t in 1 2; do
  "$fr" bench dem --packing "$packing" --steps "$steps" --runs 1 -j $t --json > "$work/frostrock_$t.json"
done
dt=$(python3 -c "import json;print(json.load(open('$work/frostrock_1.json'))['time_step_s'])")

# LAMMPS (bench/peers/lammps.sh)
lammps_prepare "$packing" "$dt" "$steps" "$work"
lammps_run 1 "$work/lammps_1.log"
lammps_run 2 "$work/lammps_2.log"

# YADE
for t in 1 2; do
  PACKING="$packing" STEPS=$steps DT=$dt OUT="$work/yade_$t.json" "$yade" -n -x -j $t "$here/yade_bench.py" > "$work/yade_$t.out" 2>&1 || true
done

python3 - "$work" "$steps" <<'PY'
import json, re, sys, os
work, steps = sys.argv[1], int(sys.argv[2])
# cpu_s: process CPU seconds of the timed steps (all threads/ranks); per CPU
# second is the figure that survives a machine shared with other work.
row = "%-10s %-8s %10s %10s %10s %14s %16s"
print(row % ("code", "threads", "particles", "wall_s", "cpu_s", "part-steps/s", "per CPU second"))
def show(code, t, n, s, wall, cpu):
    per_cpu = "%16.3e" % (n * s / cpu) if cpu else "%16s" % "-"
    print("%-10s %-8d %10d %10.2f %10.2f %14.3e %s" % (code, t, n, wall, cpu or 0, n * s / wall, per_cpu))
for t in (1, 2):
    r = json.load(open(f"{work}/frostrock_{t}.json"))
    show("frostrock", t, r["particles"], r["steps"], r["wall_s"], r.get("cpu_s"))
for t in (1, 2):
    log = open(f"{work}/lammps_{t}.log").read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    c = re.search(r"([0-9.]+)% CPU use with (\d+) MPI tasks", log)
    if m:
        w, p, s, n = float(m[1]), int(m[2]), int(m[3]), int(m[4])
        cpu = w * float(c[1]) / 100 * int(c[2]) if c else None
        show("lammps", p, n, s, w, cpu)
    else:
        print("lammps %d: no loop time in the log" % t)
for t in (1, 2):
    f = f"{work}/yade_{t}.json"
    if os.path.exists(f):
        r = json.load(open(f))
        show("yade", t, r["particles"], r["steps"], r["wall_s"], r.get("cpu_s"))
    else:
        print("yade %d: failed, see %s/yade_%d.out" % (t, work, t))
print("cpu:", json.load(open(f"{work}/frostrock_1.json")).get("cpu_model") or "unknown")
PY
