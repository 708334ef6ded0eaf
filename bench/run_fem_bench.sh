#!/usr/bin/env bash
# FEM reference scaling (issue 3): the pressed-sand case at 100 x 50, 400 x 200 and 1600 x 800
# Q1 elements (refine 1, 4, 16) with the automatic linear solver (MUMPS below 200 000 dofs,
# CG + AMG above) and, up to 400 x 200, the direct solver for comparison; each on 1 and on 2
# MPI ranks. Runs are interleaved (1 rank, 2 ranks, 1 rank, ...) and repeated; prints the
# median solve wall time (without output), Newton and CG iterations, microseconds per dof, and
# the 2-rank speed-up as the ratio of the medians; under each row the same per phase (setup:
# mesh, partition, dofs and constraints; assembly; linear solve; L2 projection of tr eps).
# Usage: bench/run_fem_bench.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
build=${1:-build}
repeats=${2:-3}
tool="$build/fem_reference/msdm-fem"
[ -x "$tool" ] || { echo "build first: $tool is missing"; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-10s %-7s %10s %7s %7s %12s %12s %9s %9s %8s\n' elements solver dofs newton cg_its \
  1rank_s 2ranks_s us/dof_1 us/dof_2 speedup
run() { # refine solver
  for k in $(seq "$repeats"); do
    "$tool" cases/pressed_sand.toml --out "$tmp/r$1$2n1k$k" --refine "$1" --constants lattice \
      --linear-solver "$2" > /dev/null
    mpirun --oversubscribe -np 2 "$tool" cases/pressed_sand.toml --out "$tmp/r$1$2n2k$k" \
      --refine "$1" --constants lattice --linear-solver "$2" > /dev/null
  done
  python3 - "$tmp" "$1" "$2" "$repeats" <<'PY'
import json, statistics, sys
tmp, r, solver, n = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
def runs(ranks):
    return [json.load(open(f"{tmp}/r{r}{solver}n{ranks}k{k}/summary.json")) for k in range(1, n + 1)]
one, two = runs(1), runs(2)
t1 = statistics.median(s["timings_s"]["total"] for s in one)
t2 = statistics.median(s["timings_s"]["total"] for s in two)
v = one[0]["solver"]
print("%-10s %-7s %10d %7d %7d %12.2f %12.2f %9.2f %9.2f %8.2f" % (
    "%dx%d" % (99 * r, 49 * r), solver, v["dofs"], v["newton_iterations"],
    v["linear_iterations"], t1, t2, 1e6 * t1 / v["dofs"], 1e6 * t2 / v["dofs"], t1 / t2))
# Where the time goes: median seconds per phase on 1 and 2 ranks and their ratio.
for phase in ("setup", "assembly", "linear_solve", "projection"):
    p1 = statistics.median(s["timings_s"][phase] for s in one)
    p2 = statistics.median(s["timings_s"][phase] for s in two)
    print("%21s %-12s %12.2f %12.2f %28.2f" % ("", phase, p1, p2, p1 / max(p2, 1e-9)))
PY
}
run 1 direct
run 4 direct
run 1 amg
run 4 amg
run 16 amg
