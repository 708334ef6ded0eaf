#!/usr/bin/env python3
"""Steady-state wear rates of a sweep, one Markdown row per run (docs/g65.md, "The
final-numerics rerun").

Usage: scripts/rates_table.py SWEEP_FOLDER
SWEEP_FOLDER holds a sweep.csv (`msdm run CASE --out SWEEP_FOLDER`, or a wear report's
sweeps/<name>/). Prints material, load, the rate with its 95 % half-width, the run-in, whether
the rate is stationary after it, the volume worn over the whole run, the mean sand damage and
the run's wall time.
"""
import csv
import os
import sys


def main(folder):
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    print("| material | load (N) | rate (mm^3/m) | 95 % half-width | stationary | worn (mm^3) "
          "| sand damage (%) | s per run |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        half = r["wear_rate_ci95_half"] or "-"
        stationary = {"1": "yes", "0": "**no**"}.get(r["wear_rate_stationary"], "-")
        print(f"| {r['material']} | {float(r['load_N']):g} | {float(r['wear_rate']):.3f} | "
              f"{half if half == '-' else format(float(half), '.3f')} | {stationary} | "
              f"{float(r['volume_loss']):.3f} | {float(r['mean_sand_damage_pct']):.1f} | "
              f"{float(r['seconds']):.0f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
