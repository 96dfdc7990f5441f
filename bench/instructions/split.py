"""Instructions per particle-step and per pair-step from two cachegrind runs
of `frostrock bench dem` (their difference), split by function.
usage: split.py CG_SHORT CG_LONG BENCH_JSON STEP_DIFFERENCE"""
import collections
import json
import sys


def per_function(path):
    """Instruction counts by function name, and the total."""
    counts, fn = collections.Counter(), None
    for line in open(path):
        if line.startswith("fn="):
            fn = line[3:].strip()
        elif fn and line[:1].isdigit():
            parts = line.split()
            if len(parts) >= 2:
                counts[fn] += int(parts[1])
    return counts


short, long_, bench, steps = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
run = json.load(open(bench))
a, b = per_function(short), per_function(long_)
diff = {k: b[k] - a.get(k, 0) for k in b}
total = sum(diff.values())
n, pairs = run["particles"], run["verlet_pairs"]
print(f"{n} particles, {pairs} pairs, kernel {run['pair_kernel']}, {steps} steps counted")
print(f"instructions per particle-step {total / steps / n:.1f}, per pair-step {total / steps / pairs:.1f}")
groups = {
    "pair pass (run_chunk)": lambda k: "pairs::run_chunk" in k or "pairs::chunk_body" in k,
    "integrate pass": lambda k: "integrate" in k,
    "walls": lambda k: "walls::" in k,
}
rest = total
for name, match in groups.items():
    c = sum(v for k, v in diff.items() if match(k))
    rest -= c
    print(f"  {name:24s} {c / steps / pairs:7.1f} per pair-step  {100 * c / total:5.1f} %")
print(f"  {'the rest':24s} {rest / steps / pairs:7.1f} per pair-step  {100 * rest / total:5.1f} %")
