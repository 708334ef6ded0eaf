#!/usr/bin/env bash
# Engine throughput against a peer, side by side on this machine (issue 2's performance
# target): msdm's symplectic Euler step with the full bond law on a 200 x 50 moore lattice,
# one thread, against LAMMPS (Debian package 'lammps') running the same lattice as harmonic
# bonds with fix nve on one core. Runs alternate, medians are compared; the target is a ratio
# of at least 2. Also reports the 2000 x 500 lattice, 2 threads, and bytes per site against the
# 256-byte target (a 10^7-site lattice in at most 4 GiB).
# Usage: bench/run_engine_bench.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
build=${1:-build}
repeats=${2:-5}
here=$(cd "$(dirname "$0")" && pwd)
engine="$build/bench/msdm_bench_engine"
[ -x "$engine" ] || { echo "build first: $engine is missing (make build)"; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

engine_rate() { # filter -> site_steps_per_s of one run
  OMP_NUM_THREADS=${2:-1} "$engine" --benchmark_filter="$1" --benchmark_format=json 2>/dev/null |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["benchmarks"][0]["site_steps_per_s"])'
}

lammps_rate() { # one run of the peer at 200 x 50
  local steps=20000
  (cd "$tmp" && OMP_NUM_THREADS=1 lmp -in "$here/lammps_square_lattice.in" -var NX 200 -var NY 50 \
     -var STEPS $steps -log none -screen "$tmp/lmp.out" >/dev/null 2>&1)
  awk -v s=$steps '/^Loop time of/ {t=$4; n=$(NF-1)} END {printf "%.6g\n", n * s / t}' "$tmp/lmp.out"
}

have_lammps=1
command -v lmp >/dev/null 2>&1 || have_lammps=0
: > "$tmp/msdm"; : > "$tmp/lammps"
for k in $(seq "$repeats"); do
  engine_rate 'MooreStep/nx:200/ny:50/threads:1/' >> "$tmp/msdm"
  [ $have_lammps = 1 ] && lammps_rate >> "$tmp/lammps"
  echo "  run $k/$repeats done" >&2
done
mega() { awk -v v="$1" 'BEGIN {printf "%.1f", v / 1e6}'; }
m=$(median < "$tmp/msdm")
echo "msdm   200 x 50 moore, 1 thread : $(mega "$m") M site-steps/s (median of $repeats)"
if [ $have_lammps = 1 ]; then
  l=$(median < "$tmp/lammps")
  echo "LAMMPS 200 x 50, 8 harmonic bonds, 1 core: $(mega "$l") M site-steps/s (median of $repeats)"
  awk -v m="$m" -v l="$l" 'BEGIN {r = m / l; printf "ratio msdm/LAMMPS: %.2f (target >= 2: %s)\n", r, (r >= 2) ? "met" : "NOT met"}'
else
  echo "LAMMPS not installed (apt-get install lammps): no peer ratio"
fi
# 10^6 sites: the fused sweep on 1 and on 2 threads (repeats each, alternating), the 2-thread
# efficiency (goal >= 85 %), and the memory ceiling of one core: its bandwidth (an in-place
# update over 256 MiB arrays) over the bytes the fused sweep must move per site-step.
: > "$tmp/big1"; : > "$tmp/big2"; : > "$tmp/bw"
for k in $(seq "$repeats"); do
  engine_rate 'MooreStep/nx:2000/ny:500/threads:1/' >> "$tmp/big1"
  engine_rate 'MooreStep/nx:2000/ny:500/threads:2/' 2 >> "$tmp/big2"
  OMP_NUM_THREADS=1 "$engine" --benchmark_filter='OneCoreBandwidth/kernel:1' --benchmark_format=json 2>/dev/null |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["benchmarks"][0]["bytes_per_s"])' >> "$tmp/bw"
done
b1=$(median < "$tmp/big1"); b2=$(median < "$tmp/big2"); bw=$(median < "$tmp/bw")
streamed=$(OMP_NUM_THREADS=1 "$engine" --benchmark_filter='MooreStepFusion/nx:2000/ny:500/fused:1' \
  --benchmark_min_time=0.01 --benchmark_format=json 2>/dev/null |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["benchmarks"][0]["streamed_bytes_per_site_step"])')
echo "msdm 2000 x 500, 1 thread : $(mega "$b1") M site-steps/s (median of $repeats; goal >= 100)"
echo "msdm 2000 x 500, 2 threads: $(mega "$b2") M site-steps/s (median of $repeats)"
awk -v a="$b1" -v b="$b2" 'BEGIN {e = b / (2 * a); printf "  2-thread efficiency: %.0f %% (goal >= 85 %%: %s)\n", 100 * e, (e >= 0.85) ? "met" : "NOT met"}'
awk -v bw="$bw" -v s="$streamed" -v a="$b1" 'BEGIN {c = bw / s; printf "  one core moves %.1f GB/s; the fused sweep moves at least %.0f B per site-step: memory ceiling %.0f M site-steps/s, reached %.0f %%\n", bw / 1e9, s, c / 1e6, 100 * a / c}'
"$engine" --benchmark_filter=TenMillion --benchmark_format=json 2>/dev/null | python3 -c '
import json,sys
b=json.load(sys.stdin)["benchmarks"][0]
print("memory: %.0f bytes/site (target <= 256); 10^7 sites: %.2f GiB (target <= 4)" % (b["bytes_per_site"], b["GiB"]))'
# The wear suite's specimens at 200 x 50, one thread: plain, node-based free surfaces (edge bond
# classes: per-bond parameters), the chapter-4 composite (unlike-site bonds). Ratios to plain.
for p in 0 1 2; do
  : > "$tmp/spec$p"
  for k in $(seq "$repeats"); do engine_rate "SpecimenStep/plate:$p/" >> "$tmp/spec$p"; done
done
p0=$(median < "$tmp/spec0"); p1=$(median < "$tmp/spec1"); p2=$(median < "$tmp/spec2")
echo "specimen step 200 x 50, 1 thread: plain $(mega "$p0"), node-based $(mega "$p1"), composite $(mega "$p2") M site-steps/s"
awk -v a="$p0" -v b="$p1" -v c="$p2" 'BEGIN {printf "  plain/node-based %.2f, plain/composite %.2f (target: composite as fast as plain)\n", a / b, a / c}'
# Whether the bond kernels were vectorised on this machine: packed square roots in their object
# (a scalar kernel has none; GCC drops to scalar without a word when it cannot if-convert).
obj=$(find "$build/msdm" -name 'bond_kernels.cpp.o' | head -1)
if [ -n "$obj" ] && command -v objdump >/dev/null; then
  n=$(objdump -d --no-show-raw-insn "$obj" | grep -c 'vsqrtpd' || true)
  echo "bond kernels: $n packed sqrt instructions in $(basename "$obj") ($([ "$n" -gt 0 ] && echo vectorised || echo 'NOT vectorised'))"
fi
# Masked stores (vmaskmovpd): GCC makes them of 'c ? new : old' stored back in place; on AMD
# cores they cost several times a plain store, and they took a quarter of the bond loop (issue
# 18). The bond and integrator loops are written so that there should be none.
for name in bond_kernels integrator; do
  o=$(find "$build/msdm" -name "$name.cpp.o" | head -1)
  if [ -n "$o" ] && command -v objdump >/dev/null; then
    m=$(objdump -d --no-show-raw-insn "$o" | grep -c 'vmaskmov\|vpmaskmov' || true)
    echo "$name: $m masked stores (expected 0)"
  fi
done
# Spills in the bond kernels' vector loops (stack stores and reads per loop, by instantiation).
command -v objdump >/dev/null && python3 "$here/kernel_spills.py" "$build"
