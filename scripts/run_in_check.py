#!/usr/bin/env python3
"""Where a run's run-in cut falls with and without its bursts: one Markdown row per run of a
sweep (docs/g65.md, "Depth and width alone, over longer runs").

Wear comes in bursts (one pass taking out a cluster of 50-450 sites against a background of a
few). MSER's cut minimises the variance of what is left, so on the raw wear it tends to land
just after the last burst of a run's first half. Since 2026-12-21 the toolkit searches its cut
on the wear with its bursts replaced (Hampel's identifier: a pass more than 3 robust standard
deviations from the running median of 5 passes takes the median's value;
msdm/src/wear_rate.cpp). This check repeats both cuts on the per-pass wear: MSER on the raw wear
(the earlier rule) and MSER without the bursts (the toolkit's rule now; its column should equal
`run_in_passes` of sweep.csv's estimator). Both rates are the raw wear after the cut, scaled by
the run's own rate and cut in summary.json (a pass's distance is the same throughout a run).
An analysis aid, not the toolkit's estimator.

Usage: scripts/run_in_check.py SWEEP_FOLDER
SWEEP_FOLDER holds runs/<run>/passes.csv and summary.json (`msdm run CASE --out SWEEP_FOLDER`).
"""
import csv
import json
import os
import sys


# The start of summary.json's wear_rate.method for the rule this check repeats
# (kWearRateMethod in msdm/include/msdm/wear_rate.hpp).
CURRENT_METHOD = "MSER run-in on the wear with its bursts replaced"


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


def median(v):
    s = sorted(v)
    m = len(s) // 2
    return s[m] if len(s) % 2 else 0.5 * (s[m - 1] + s[m])


def without_bursts(y, half=2, threshold=3.0):
    """Hampel's identifier as msdm/src/wear_rate.cpp applies it."""
    n = len(y)
    m = [median(y[max(0, k - half):min(n, k + half + 1)]) for k in range(n)]
    dev = [abs(a - b) for a, b in zip(y, m)]
    mad = median(dev)
    scale = 1.4826 * mad if mad > 0 else 1.2533 * sum(dev) / n
    return [mk if d > threshold * scale else yk for yk, mk, d in zip(y, m, dev)]


def row(run_dir):
    with open(os.path.join(run_dir, "passes.csv"), newline="") as f:
        worn = [int(r["worn_sites"]) for r in csv.DictReader(f)]
    with open(os.path.join(run_dir, "summary.json")) as f:
        rate = json.load(f)["wear_rate"]
    n = len(worn)
    stored_cut = rate["run_in_passes"]
    mean_after = sum(worn[stored_cut:]) / (n - stored_cut)
    per_site = rate["rate"] / mean_after if mean_after > 0 else 0.0

    def rate_after(cut):
        return per_site * sum(worn[cut:]) / (n - cut)

    raw_cut = mser_cut(worn)
    cut = mser_cut(without_bursts(worn))
    if rate.get("method", "").startswith(CURRENT_METHOD) and cut != stored_cut:
        sys.exit(f"{run_dir}: this check cuts at {cut}, the toolkit's rule at {stored_cut}: "
                 "the two rules differ")
    total = sum(worn)
    bursts = [v for v in worn if v >= 50]
    share = sum(bursts) / total if total else 0.0
    return (f"| {os.path.basename(run_dir)} | {n} | {max(worn) if worn else 0} | {len(bursts)} | "
            f"{100 * share:.0f} | {stored_cut} | {raw_cut} | {rate_after(raw_cut):.3f} | "
            f"{cut} | {rate_after(cut):.3f} |")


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
          "| cut in summary.json | cut on the raw wear | rate after it (mm^3/m) "
          "| cut without the bursts | rate after it (mm^3/m) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
