#!/bin/bash
# Count the instructions a DEM step executes, free of the machine's timing
# noise: valgrind's cachegrind runs `frostrock bench dem --packing` at two
# step counts, and the difference (set-up cancels) is split per function.
# usage: bench/instructions/count.sh PACKING [THREADS=1] [STEPS_A=10] [STEPS_B=40]
# env:   FROSTROCK (default: frostrock on PATH, else target/release/frostrock)
# needs: valgrind, python3
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
packing=$(realpath "$1")
threads=${2:-1}
a=${3:-10}
b=${4:-40}
fr=${FROSTROCK:-$(command -v frostrock || echo "$here/../../target/release/frostrock")}
work=$(mktemp -d)
for s in "$a" "$b"; do
  valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$work/cg.$s" \
    "$fr" bench dem --packing "$packing" --steps "$s" --runs 1 -j "$threads" --json > "$work/run.$s.json" 2> "$work/vg.$s.log"
done
python3 "$here/split.py" "$work/cg.$a" "$work/cg.$b" "$work/run.$b.json" $((b - a))
rm -rf "$work"
