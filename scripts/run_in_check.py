#!/usr/bin/env python3
"""Where MSER puts a run's run-in cut, and where it would put it if bursts could not move it:
one Markdown row per run of a sweep (docs/g65.md, "Depth and width alone, over longer runs").

Wear comes in bursts (one pass taking out a cluster of 50-450 sites against a background of a
few), and MSER's cut minimises the variance of what is left, so it tends to land just after
the last burst of a run's first half. This check repeats the toolkit's cut (MSER over cuts up
to half the passes, msdm/src/wear_rate.cpp) on the per-pass wear, and again on the same wear
with every pass above the run's 90th percentile clipped to it; both rates are the raw wear
after the cut, scaled by the toolkit's own rate over its cut (a pass's distance is the same
throughout a run). An analysis aid, not the toolkit's estimator.

Usage: scripts/run_in_check.py SWEEP_FOLDER
SWEEP_FOLDER holds runs/<run>/passes.csv and summary.json (`msdm run CASE --out SWEEP_FOLDER`).
"""
import csv
import json
import os
import sys


def mser_cut(y):
    """The earliest d <= n/2 minimising var(y[d:]) / (n - d)."""
    n = len(y)
    best, best_d = None, 0
    for d in range(n // 2 + 1):
        rest = y[d:]
        mean = sum(rest) / len(rest)
        value = sum((v - mean) ** 2 for v in rest) / len(rest) / (n - d)
        if best is None or value < best:
            best, best_d = value, d
    return best_d


def row(run_dir):
    with open(os.path.join(run_dir, "passes.csv"), newline="") as f:
        worn = [int(r["worn_sites"]) for r in csv.DictReader(f)]
    with open(os.path.join(run_dir, "summary.json")) as f:
        rate = json.load(f)["wear_rate"]
    n = len(worn)
    cut = mser_cut(worn)
    p90 = sorted(worn)[int(0.9 * (n - 1))]
    clipped_cut = mser_cut([min(v, p90) for v in worn])
    mean_after = sum(worn[cut:]) / (n - cut)
    per_site = rate["rate"] / mean_after if mean_after > 0 else 0.0
    clipped_rate = per_site * sum(worn[clipped_cut:]) / (n - clipped_cut)
    total = sum(worn)
    bursts = [v for v in worn if v >= 50]
    share = sum(bursts) / total if total else 0.0
    return (f"| {os.path.basename(run_dir)} | {n} | {max(worn) if worn else 0} | {len(bursts)} | "
            f"{100 * share:.0f} | {rate['run_in_passes']} | {cut} | {rate['rate']:.3f} | {p90} | "
            f"{clipped_cut} | {clipped_rate:.3f} |")


def main(folder):
    runs_dir = os.path.join(folder, "runs")
    rows = []
    for run in sorted(os.listdir(runs_dir)):
        d = os.path.join(runs_dir, run)
        if os.path.exists(os.path.join(d, "passes.csv")):
            rows.append(row(d))
    if not rows:
        sys.exit(f"{runs_dir}: no runs/<run>/passes.csv")
    print("| run | passes | largest pass (sites) | passes >= 50 sites | their share of the wear (%) "
          "| toolkit's cut | this check's cut | rate (mm^3/m) | 90th percentile (sites) "
          "| cut on the clipped wear | rate after it (mm^3/m) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
