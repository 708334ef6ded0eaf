#!/usr/bin/env python3
"""Writes a wear gates file from a wear report's summary.json (msdm-validate wear --out DIR).

Every claim gets goal gates (the thesis's finding holds on the point values, and holds with its
uncertainty: docs/validation.md, "Verdicts") and regression gates that record the
measured metrics as baselines, so a later change of the physics or numerics that makes a metric
worse fails CI until it is re-recorded on purpose (and said on the issue, with the numbers).

  scripts/record_wear_gates.py REPORT/summary.json SUITE_NAME > validation/wear_gates.toml
"""
import datetime
import json
import sys

HIGHER = ("holds", "spearman", "kendall", "exact_order", "r2_min", "monotone_min",
          "interior_max", "robust", "rises_for_all", "verdict_u_holds", "p_claim")
LOWER = ("max_relative_change",)


def direction(metric):
    leaf = metric.rsplit(".", 1)[-1]
    if any(leaf.startswith(h) for h in HIGHER):
        return "higher"
    if any(leaf.startswith(l) for l in LOWER):
        return "lower"
    return None


def main():
    report, suite = sys.argv[1], sys.argv[2]
    metrics = json.load(open(report))["metrics"]
    today = datetime.date.today().isoformat()
    print(f"# Gates of {suite}, recorded {today} by scripts/record_wear_gates.py from")
    print("# `msdm-validate wear`. Goals: the thesis's finding holds (unmet goals do not fail CI).")
    print("# Regressions: the measured metric may not get worse than its baseline by more than the")
    print("# tolerance (the runs are deterministic; the tolerance only absorbs last-digit noise).")
    for name, value in sorted(metrics.items()):
        if not name.startswith("wear."):
            continue
        better = direction(name)
        if better is None:
            continue
        gid = name.replace(".", "_")
        if name.endswith(".holds") or name.endswith(".verdict_u_holds"):
            how = " with its uncertainty (at 95 %)" if name.endswith("verdict_u_holds") else ""
            print(f'\n[[gate]]\nname = "goal_{gid}"\nmetric = "{name}"\nkind = "goal"')
            print(f'better = "higher"\nthreshold = 1.0')
            print(f'why = "the finding {name.split(".")[2]} (cases/experiments/findings.csv) holds{how} on sweep {name.split(".")[1]}"')
        print(f'\n[[gate]]\nname = "regression_{gid}"\nmetric = "{name}"\nkind = "regression"')
        print(f'better = "{better}"\nbaseline = {value:.6g}\ntolerance = 0.001')
        print(f'why = "recorded {today}; may not get worse"')


if __name__ == "__main__":
    main()
