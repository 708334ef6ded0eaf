#!/bin/sh
# The thesis-code replica (issue 13), never part of the tests: one run on one thread, median of
# REPS, side by side with the thesis preset on the same material and load in the same script:
#  - site updates per second of the replica (metal sites x metal sub-steps / seconds) against
#    the thesis's own program (Free Pascal -O2: about 7.2 M sites/s on one core of this
#    machine, the figure quoted in the issue; target: not slower);
#  - runs per second, replica against the thesis preset (bench/g65_thesis_one.toml).
# Usage: bench/run_thesis_code_bench.sh [build dir] [reps]
set -eu
BUILD=${1:-build}
REPS=${2:-3}
MSDM=$BUILD/msdm/msdm
OUT=${OUT:-$BUILD/bench_thesis_code}
rm -rf "$OUT"
mkdir -p "$OUT"
for r in $(seq 1 "$REPS"); do
  "$MSDM" --threads 1 run bench/g65_thesis_code_one.toml --out "$OUT/replica_$r" --quiet >/dev/null
  "$MSDM" --threads 1 run bench/g65_thesis_one.toml --out "$OUT/preset_$r" --quiet >/dev/null
done
python3 - "$OUT" "$REPS" <<'PY'
import json, statistics, sys
out, reps = sys.argv[1], int(sys.argv[2])
def load(kind, r):
    return json.load(open(f"{out}/{kind}_{r}/summary.json"))
rep = [load("replica", r) for r in range(1, reps + 1)]
pre = [load("preset", r) for r in range(1, reps + 1)]
t_rep = statistics.median(s["timings_s"]["total"] for s in rep)
t_pre = statistics.median(s["timings_s"]["total"] for s in pre)
sub = rep[0]["thesis_code"]["metal_substeps"]
rate = 109 * 57 * sub / t_rep / 1e6
print(f"replica: {t_rep:.2f} s per run (median of {reps}), {sub} metal sub-steps, "
      f"{rate:.1f} M site updates/s; thesis program (quoted) 7.2 M: ratio {rate / 7.2:.2f} (target >= 1)")
print(f"thesis preset: {t_pre:.2f} s per run; replica runs per second / preset's: {t_pre / t_rep:.2f}")
PY
