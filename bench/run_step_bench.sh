#!/bin/sh
# Cost of one rubber-wheel step at the thesis's resolution (issue 18), never part of the tests:
# one run each of the physical preset (Cu 110 at 85 N, ch3_loads.toml's lattice), a 20 % SiC
# composite (ch4_fractions.toml's specimen), the thesis preset, the final wear rerun's numerics
# over 4 passes and over 48 (long_run), on one thread; us per step = the run's wall time / its
# steps, median of REPS.
# With PEER=/path/to/another/msdm the same runs of that binary are interleaved with these and
# the ratio of medians is printed (side by side, so the shared machine's load cancels).
# Usage: bench/run_step_bench.sh [build dir] [reps]
set -eu
BUILD=${1:-build}
REPS=${2:-5}
OUT=${OUT:-$BUILD/bench_step}
PEER=${PEER:-}
rm -rf "$OUT"
mkdir -p "$OUT"

one() { # binary label case rep
  "$1" --threads 1 run "bench/g65_$3_one.toml" --out "$OUT/$2_$3_$4" --quiet >/dev/null
  python3 -c "
import json; s = json.load(open('$OUT/$2_$3_$4/summary.json'))
print(1e6 * s['timings_s']['total'] / s['time']['steps'])" >> "$OUT/$2_$3.us"
}

for c in physical composite thesis final_numerics long_run; do
  for r in $(seq 1 "$REPS"); do
    one "$BUILD/msdm/msdm" this "$c" "$r"
    [ -n "$PEER" ] && one "$PEER" peer "$c" "$r"
  done
done
python3 - "$OUT" "$PEER" <<'PY'
import os, statistics, sys
out, peer = sys.argv[1], sys.argv[2]
goals = {"physical": 60, "composite": 100, "thesis": 40, "final_numerics": None, "long_run": None}
def med(label, case):
    with open(os.path.join(out, f"{label}_{case}.us")) as f:
        v = [float(x) for x in f]
    return statistics.median(v), v
print("| case | us per step (median) | runs | goal (us) |" + (" peer (us) | peer / this |" if peer else ""))
print("|---|---|---|---|" + ("---|---|" if peer else ""))
for case, goal in goals.items():
    m, v = med("this", case)
    row = f"| {case} | {m:.1f} | {', '.join(f'{x:.1f}' for x in v)} | {goal if goal else '-'} |"
    if peer:
        p, _ = med("peer", case)
        row += f" {p:.1f} | {p / m:.2f} |"
    print(row)
PY
