#!/bin/sh
# The full thesis-figure set (validation/figures.toml, issue 7) from a cold start: every sweep,
# the strain maps and the pass animation, on 2 workers, timed against the target of 30 minutes
# on this machine. Never part of the tests (CI renders the reduced set, validation_figures).
# With GALLERY=docs it also rewrites docs/gallery.md and docs/gallery/*.png.
# Usage: bench/run_figures_bench.sh [build dir]
set -eu
BUILD=${1:-build}
OUT=${OUT:-$BUILD/bench_figures}
GALLERY=${GALLERY:-}
XVFB=""
if [ -z "${DISPLAY:-}" ]; then XVFB="xvfb-run -a"; fi
rm -rf "$OUT"
start=$(date +%s)
# shellcheck disable=SC2086
$XVFB "$BUILD/validation/msdm-validate" figures --out "$OUT" --jobs 2 \
  ${GALLERY:+--gallery "$GALLERY"}
end=$(date +%s)
python3 -c "
s = $end - $start
print(f'full figure set: {s} s = {s / 60:.1f} min; target 30 min: ratio {s / 1800:.2f} '
      f'({\"met\" if s <= 1800 else \"NOT met\"})')"
