#!/bin/bash
# frostrock against LAMMPS in alternated rounds on one packing, so that the
# machine's swings fall on both: the median of the per-round ratios is the
# figure to quote on a shared machine.
# usage: bench/peers/paired.sh PACKING [STEPS=300] [ROUNDS=6] [THREADS=2]
# env:   FROSTROCK, LMP, WORK as for run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
packing=$(realpath "$1")
steps=${2:-300}
rounds=${3:-6}
threads=${4:-2}
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
fr=${FROSTROCK:-$(command -v frostrock || echo "$here/../../target/release/frostrock")}
source "$here/lammps.sh"
echo "packing $packing, $steps steps, $rounds rounds, $threads threads/ranks, work dir $work"

frostrock_rate() {
  "$fr" bench dem --packing "$packing" --steps "$steps" --runs 1 -j "$threads" --json > "$work/fr.json"
  python3 -c "import json;print(json.load(open('$work/fr.json'))['particle_steps_per_s'])"
}
# LAMMPS as run.sh sets it up (bench/peers/lammps.sh), at frostrock's time step
frostrock_rate > /dev/null
dt=$(python3 -c "import json;print(json.load(open('$work/fr.json'))['time_step_s'])")
lammps_prepare "$packing" "$dt" "$steps" "$work"
lammps_rate() {
  lammps_run "$threads" "$work/lammps.log"
  python3 -c "
import re;m=re.search(r'Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms',open('$work/lammps.log').read())
print(int(m[4])*int(m[3])/float(m[1]))"
}
: > "$work/rounds.txt"
for r in $(seq 1 "$rounds"); do
  if [ $((r % 2)) -eq 1 ]; then f=$(frostrock_rate); l=$(lammps_rate); else l=$(lammps_rate); f=$(frostrock_rate); fi
  echo "$f $l" >> "$work/rounds.txt"
done
python3 - "$work/rounds.txt" <<'PY'
import statistics, sys
rows = [tuple(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
for k, (f, l) in enumerate(rows, 1):
    print(f"round {k}: frostrock {f:.3e}  lammps {l:.3e}  ratio {f / l:.3f}")
fs, ls = [f for f, _ in rows], [l for _, l in rows]
rs = sorted(f / l for f, l in rows)
print(f"medians: frostrock {statistics.median(fs):.3e}, lammps {statistics.median(ls):.3e}; "
      f"ratio median {statistics.median(rs):.3f} (range {rs[0]:.3f}-{rs[-1]:.3f})")
PY
# the machine the ratio belongs to (frostrock's report names its CPU)
python3 -c "import json;print('cpu:', json.load(open('$work/fr.json')).get('cpu_model') or 'unknown')"
