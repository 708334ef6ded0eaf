#!/usr/bin/env bash
# FEM reference scaling (issue 3): the pressed-sand case at 100 x 50, 400 x 200 and 1600 x 800
# Q1 elements (refine 1, 4, 16), serial, with the automatic linear solver (UMFPACK below
# 200 000 dofs, CG + AMG above) and, up to 400 x 200, the direct solver for comparison. Prints
# the solve wall time (without output), Newton and CG iterations, and microseconds per dof.
# Usage: bench/run_fem_bench.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
tool="$build/fem_reference/msdm-fem"
[ -x "$tool" ] || { echo "build first: $tool is missing"; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '%-10s %-8s %10s %8s %8s %10s %10s\n' elements solver dofs newton cg_its solve_s us/dof
run() { # refine solver
  "$tool" cases/pressed_sand.toml --out "$tmp/r$1$2" --refine "$1" --constants lattice \
    --linear-solver "$2" > /dev/null
  python3 - "$tmp/r$1$2/summary.json" "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); r = int(sys.argv[2])
v = s["solver"]; t = s["timings_s"]["total"]
print("%-10s %-8s %10d %8d %8d %10.2f %10.2f" % ("%dx%d" % (99 * r, 49 * r), sys.argv[3],
      v["dofs"], v["newton_iterations"], v["linear_iterations"], t, 1e6 * t / v["dofs"]))
PY
}
run 1 direct
run 4 direct
run 1 amg
run 4 amg
run 16 amg
