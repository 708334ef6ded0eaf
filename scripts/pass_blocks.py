#!/usr/bin/env python3
"""A column of passes.csv as means over successive blocks of passes, one Markdown row per run of
a sweep (docs/g65.md, "Run length"): whether a run's wear per pass has stopped falling, or
(--column) where its grains went.

Usage: scripts/pass_blocks.py SWEEP_FOLDER [BLOCK] [--column NAME]
SWEEP_FOLDER holds runs/<run>/passes.csv (`msdm run CASE --out SWEEP_FOLDER`); BLOCK is the
block length in passes (default 20). A last block shorter than BLOCK is left out. NAME is the
column averaged (default worn_sites, sites worn per pass), e.g. grain_travel_spacings or
unloaded_pct (docs/outputs.md); empty cells (a grain with nothing left) are left out of their
block's mean, and a block with none prints "-". A column the file does not have is an error
(exit 2) naming the run and the columns it has.
"""
import argparse
import csv
import os
import sys


def blocks(passes_csv, block, column):
    with open(passes_csv, newline="") as f:
        reader = csv.DictReader(f)
        if column not in (reader.fieldnames or []):
            print(f"pass_blocks.py: {passes_csv} has no column '{column}'; it has: "
                  + ", ".join(reader.fieldnames or []), file=sys.stderr)
            sys.exit(2)
        cells = [r[column] for r in reader]
    n = len(cells) // block
    out = []
    for k in range(n):
        values = [float(c) for c in cells[k * block:(k + 1) * block] if c != ""]
        out.append(sum(values) / len(values) if values else None)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder")
    ap.add_argument("block", nargs="?", type=int, default=20)
    ap.add_argument("--column", default="worn_sites")
    a = ap.parse_args()
    if a.block < 1:
        ap.error(f"BLOCK must be at least 1, not {a.block}")
    runs_dir = os.path.join(a.folder, "runs")
    if not os.path.isdir(runs_dir):
        sys.exit(f"{runs_dir}: no runs/<run>/passes.csv")
    rows = []
    for run in sorted(os.listdir(runs_dir)):
        p = os.path.join(runs_dir, run, "passes.csv")
        if os.path.exists(p):
            rows.append((run, blocks(p, a.block, a.column)))
    if not rows:
        sys.exit(f"{runs_dir}: no runs/<run>/passes.csv")
    n = max(len(b) for _, b in rows)
    print("| run | " + " | ".join(f"{k * a.block + 1}-{(k + 1) * a.block}" for k in range(n)) + " |")
    print("|---|" + "---|" * n)
    for run, b in rows:
        cells = ["-" if x is None else f"{x:.1f}" for x in b] + ["-"] * (n - len(b))
        print(f"| {run} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
