#!/usr/bin/env python3
"""The grains-per-run convergence table (docs/g65.md, "Grains per run").

Usage: scripts/grains_table.py RUN_FOLDER [RUN_FOLDER ...]
Each RUN_FOLDER is what `msdm run cases/g65/studies/grains.toml --out RUN_FOLDER` wrote (or any
rubber-wheel run or sweep). Prints one Markdown row per run and pass count N: the steady-state
wear rate a run of N grains gives (summary.json wear_rate.by_passes), its 95 % half-width, the
run-in and whether the rate is stationary, and the run's seconds per pass.
"""
import json
import os
import sys


def summaries(folder):
    runs = os.path.join(folder, "runs")
    if os.path.isdir(runs):
        for name in sorted(os.listdir(runs)):
            path = os.path.join(runs, name, "summary.json")
            if os.path.exists(path):
                yield path
    elif os.path.exists(os.path.join(folder, "summary.json")):
        yield os.path.join(folder, "summary.json")


def main(folders):
    print("| material | load (N) | seed | N passes | rate (mm^3/m) | 95 % half-width | run-in "
          "| stationary | s per pass |")
    print("|---|---|---|---|---|---|---|---|---|")
    for folder in folders:
        for path in summaries(folder):
            with open(path) as f:
                s = json.load(f)
            rate = s["wear_rate"]
            for row in rate.get("by_passes", []):
                ci = row["ci95_half"]
                half = "-" if ci is None else f"{ci:.3f}"
                print(f"| {s['specimen']['name']} | {s['wheel']['load_N']:g} | {s['seed']} "
                      f"| {row['passes']} | {row['rate']:.3f} | {half} | {row['run_in_passes']} "
                      f"| {'yes' if row['stationary'] else 'no'} "
                      f"| {s['timings_s']['per_pass']:.1f} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
