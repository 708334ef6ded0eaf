#!/usr/bin/env python3
"""Sites worn per pass at the entry and along the contact, over blocks of passes: one Markdown
row per run of a sweep (docs/g65.md, "Where the window wears"). Whether a run's wear after its
early burst is the pit its grains' entry digs or wear along the contact.

Usage: scripts/region_blocks.py SWEEP_FOLDER [BLOCK] [--from-column C] [--first-pass P]

SWEEP_FOLDER holds runs/<run>/worn_sites.csv (`msdm run CASE --out SWEEP_FOLDER`; a run without
the file is left out and named). Each cell is "entry / contact": the mean sites worn per pass in
specimen columns 0 to C - 1 (default C = 40: the 20-spacing entry ramp and as much again) and in
columns C and beyond, over BLOCK passes (default 20). The blocks start at pass P (default 1); a
run extended from one begun before worn_sites.csv was written has the file from its extension on
only, so give P there. A last block shorter than BLOCK is left out. Sites of the absorbing layers
(columns outside the specimen) count in neither. Standard library only.
"""

import argparse
import csv
import json
import sys
from pathlib import Path


def passes_run(run_folder):
    with open(run_folder / "passes.csv", newline="") as f:
        return sum(1 for _ in csv.DictReader(f))


def blocks(run_folder, block, first_column, first_pass, nx):
    entry, contact = {}, {}
    with open(run_folder / "worn_sites.csv", newline="") as f:
        for r in csv.DictReader(f):
            column, p = int(r["column"]), int(r["pass"])
            if 0 <= column < nx:
                side = entry if column < first_column else contact
                side[p] = side.get(p, 0) + 1
    n = (passes_run(run_folder) - first_pass + 1) // block
    cells = []
    for k in range(max(n, 0)):
        ps = range(first_pass + k * block, first_pass + (k + 1) * block)
        cells.append((sum(entry.get(p, 0) for p in ps) / block,
                      sum(contact.get(p, 0) for p in ps) / block))
    return cells


def specimen_columns(run_folder):
    summary = json.loads((run_folder / "summary.json").read_text())
    return int(summary["lattice"]["specimen_sites"][0])


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep_folder", type=Path)
    parser.add_argument("block", type=int, nargs="?", default=20, help="passes per block")
    parser.add_argument("--from-column", type=int, default=40, metavar="C",
                        help="the contact's first column (default 40)")
    parser.add_argument("--first-pass", type=int, default=1, metavar="P",
                        help="the first block's first pass (default 1)")
    opts = parser.parse_args(argv[1:])
    if opts.block < 1 or opts.first_pass < 1 or opts.from_column < 0:
        print("region_blocks.py: BLOCK and --first-pass must be at least 1, --from-column at "
              "least 0", file=sys.stderr)
        return 2
    runs_dir = opts.sweep_folder / "runs"
    if not runs_dir.is_dir():
        print(f"region_blocks.py: {runs_dir} does not exist: give a folder written by "
              "`msdm run CASE --out`", file=sys.stderr)
        return 2
    rows, without = [], []
    for run in sorted(p for p in runs_dir.iterdir() if (p / "summary.json").exists()):
        if not (run / "worn_sites.csv").exists():
            without.append(run.name)
            continue
        rows.append((run.name, blocks(run, opts.block, opts.from_column, opts.first_pass,
                                      specimen_columns(run))))
    if without:
        print(f"(no worn_sites.csv, left out: {', '.join(without)})")
    if not rows:
        print(f"region_blocks.py: {runs_dir}: no finished run with a worn_sites.csv",
              file=sys.stderr)
        return 2
    n, b, p0 = max(len(c) for _, c in rows), opts.block, opts.first_pass
    print(f"Sites worn per pass, columns 0-{opts.from_column - 1} / from column "
          f"{opts.from_column} on:")
    print("| run | " + " | ".join(f"{p0 + k * b}-{p0 + (k + 1) * b - 1}" for k in range(n)) + " |")
    print("|---|" + "---|" * n)
    for name, cells in rows:
        text = [f"{e:.1f} / {c:.1f}" for e, c in cells] + ["-"] * (n - len(cells))
        print(f"| {name} | " + " | ".join(text) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
