#!/bin/sh
# Rubber-wheel benchmarks (issue 5), never part of the tests:
#  1. site updates per second on the thesis preset, one thread, median of REPS runs, against
#     the thesis's own program (Free Pascal -O2: about 7.2 M sites/s on one core of this
#     machine, the figure quoted in the issue; target: 10x);
#  2. the chapter 3 and chapter 5 sweeps at the thesis's resolution (ch3_loads, ch5_loads,
#     ch5_speeds: 64 runs) on 2 workers (target: under 10 minutes together on 2 cores), and the
#     chapter 3 sweep again on 1 worker for the parallel efficiency. Skip with SWEEPS=0.
# Usage: bench/run_g65_bench.sh [build dir] [reps]
set -eu
BUILD=${1:-build}
REPS=${2:-3}
MSDM=$BUILD/msdm/msdm
OUT=${OUT:-$BUILD/bench_g65}
SWEEPS=${SWEEPS:-1}
rm -rf "$OUT"
mkdir -p "$OUT"

echo "== thesis preset, one run, 1 thread ($REPS repetitions)"
rates=""
for r in $(seq 1 "$REPS"); do
  "$MSDM" --threads 1 run bench/g65_thesis_one.toml --out "$OUT/one_$r" --quiet >/dev/null
  rate=$(python3 -c "
import json; s = json.load(open('$OUT/one_$r/summary.json'))
nx, ny = s['lattice']['specimen_sites']; g = s['lattice']['grain_sites']
print((nx * ny + g * g) * s['time']['steps'] / s['timings_s']['total'] / 1e6)")
  echo "  run $r: $rate M site updates/s"
  rates="$rates $rate"
done
python3 -c "
import statistics; r = [float(v) for v in '$rates'.split()]
m = statistics.median(r)
print(f'  median {m:.1f} M site updates/s; thesis program (quoted) 7.2 M: ratio {m / 7.2:.1f} (target 10)')"

[ "$SWEEPS" = 0 ] && exit 0
now() { date +%s.%N; }
echo "== chapter 3 + chapter 5 sweeps (64 runs), 2 workers, one thread each"
t0=$(now)
"$MSDM" run cases/g65/ch3_loads.toml --out "$OUT/w2/ch3" --jobs 2 --quiet >/dev/null
t1=$(now)
"$MSDM" run cases/g65/ch5_loads.toml --out "$OUT/w2/ch5_loads" --jobs 2 --quiet >/dev/null
"$MSDM" run cases/g65/ch5_speeds.toml --out "$OUT/w2/ch5_speeds" --jobs 2 --quiet >/dev/null
t2=$(now)
echo "== chapter 3 sweep (20 runs), 1 worker, 1 thread"
"$MSDM" --threads 1 run cases/g65/ch3_loads.toml --out "$OUT/w1/ch3" --jobs 1 --quiet >/dev/null
t3=$(now)
python3 -c "
total = $t2 - $t0; ch3_2 = $t1 - $t0; ch3_1 = $t3 - $t2
print(f'  64 runs on 2 workers: {total:.0f} s ({total / 64 * 2:.1f} s per run per worker; target < 600 s)')
print(f'  chapter 3: {ch3_1:.0f} s on 1 worker, {ch3_2:.0f} s on 2: parallel efficiency {ch3_1 / (2 * ch3_2):.2f}')"
