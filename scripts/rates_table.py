#!/usr/bin/env python3
"""Steady-state wear rates of a sweep, one Markdown row per run (docs/g65.md, "The
final-numerics rerun").

Usage: scripts/rates_table.py SWEEP_FOLDER
SWEEP_FOLDER holds a sweep.csv (`msdm run CASE --out SWEEP_FOLDER`, or a wear report's
sweeps/<name>/). Prints material, load, speed and mass scale, the rate with its standard uncertainty and
95 % half-width, the run-in's numerical uncertainty u_run_in (0 when the run-in settled within
half the run), whether the rate is stationary after the run-in, the volume worn over the whole
run, the mean sand damage and the run's wall time. Runs not finished yet (a sweep under way or
interrupted writes their rows without wear) are left out and counted.
"""
import csv
import os
import sys


def number(cell, fmt):
    return "-" if cell == "" else format(float(cell), fmt)


def main(folder):
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    unfinished = sum(1 for r in rows if not r["wear_rate"])
    rows = [r for r in rows if r["wear_rate"]]
    if unfinished:
        print(f"({unfinished} unfinished run{'s' if unfinished > 1 else ''} left out)")
    print("| material | load (N) | speed (m/s) | mass scale | rate (mm^3/m) | u_stat "
          "| 95 % half-width | u_run_in | stationary | worn (mm^3) | sand damage (%) | s per run |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        stationary = {"1": "yes", "0": "**no**"}.get(r["wear_rate_stationary"], "-")
        print(f"| {r['material']} | {float(r['load_N']):g} | {float(r['speed_m_s']):g} | "
              f"{float(r['mass_scale']):g} | "
              f"{float(r['wear_rate']):.3f} | {number(r['wear_rate_u_stat'], '.3f')} | "
              f"{number(r['wear_rate_ci95_half'], '.3f')} | "
              f"{number(r['wear_rate_u_run_in'], '.3f')} | {stationary} | "
              f"{float(r['volume_loss']):.3f} | {float(r['mean_sand_damage_pct']):.1f} | "
              f"{float(r['seconds']):.0f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
