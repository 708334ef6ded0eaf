#!/usr/bin/env python3
"""Sites worn per pass, as means over successive blocks of passes, one Markdown row per run of
a sweep (docs/g65.md, "Run length"): whether a run's wear per pass has stopped falling.

Usage: scripts/pass_blocks.py SWEEP_FOLDER [BLOCK]
SWEEP_FOLDER holds runs/<run>/passes.csv (`msdm run CASE --out SWEEP_FOLDER`); BLOCK is the
block length in passes (default 20). A last block shorter than BLOCK is left out.
"""
import csv
import os
import sys


def blocks(passes_csv, block):
    with open(passes_csv, newline="") as f:
        worn = [int(r["worn_sites"]) for r in csv.DictReader(f)]
    n = len(worn) // block
    return [sum(worn[k * block:(k + 1) * block]) / block for k in range(n)]


def main(folder, block):
    runs_dir = os.path.join(folder, "runs")
    rows = []
    for run in sorted(os.listdir(runs_dir)):
        p = os.path.join(runs_dir, run, "passes.csv")
        if os.path.exists(p):
            rows.append((run, blocks(p, block)))
    if not rows:
        sys.exit(f"{runs_dir}: no runs/<run>/passes.csv")
    n = max(len(b) for _, b in rows)
    print("| run | " + " | ".join(f"{k * block + 1}-{(k + 1) * block}" for k in range(n)) + " |")
    print("|---|" + "---|" * n)
    for run, b in rows:
        cells = [f"{x:.1f}" for x in b] + ["-"] * (n - len(b))
        print(f"| {run} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) == 3 else 20)
