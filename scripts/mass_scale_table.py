#!/usr/bin/env python3
"""The mass-scaling study's table (docs/g65.md, "The quasi-static limit").

Usage: scripts/mass_scale_table.py RUN_FOLDER
RUN_FOLDER is what `msdm run cases/g65/studies/mass_scale.toml --out RUN_FOLDER` wrote. Prints
one Markdown row per (material, load, mass scale): the mean worn volume over the seeds with the
seeds' spread, the mean sand damage, the mean KE/IE and the seconds per run.
"""
import json
import os
import statistics
import sys


def main(folder):
    groups = {}
    runs = os.path.join(folder, "runs")
    for name in sorted(os.listdir(runs)):
        path = os.path.join(runs, name, "summary.json")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            s = json.load(f)
        key = (s["specimen"]["name"], s["wheel"]["load_N"], s["lattice"]["mass_scale"])
        g = groups.setdefault(key, {"wear": [], "sand": [], "keie": [], "sec": []})
        g["wear"].append(s["wear"]["volume_loss_mm3"])
        g["sand"].append(s["wear"]["mean_sand_damage_pct"])
        g["keie"].append(s["diagnostics"]["ke_ie_ratio"])
        g["sec"].append(s["timings_s"]["total"])
    print("| material | load (N) | mass scale | runs | worn (mm^3), mean +- sd | sand damage (%) "
          "| KE/IE | s per run |")
    print("|---|---|---|---|---|---|---|---|")
    for key in sorted(groups, key=lambda k: (k[0], k[1], -k[2])):
        g = groups[key]
        sd = statistics.stdev(g["wear"]) if len(g["wear"]) > 1 else 0.0
        print(f"| {key[0]} | {key[1]:g} | {key[2]:g} | {len(g['wear'])} | "
              f"{statistics.mean(g['wear']):.4f} +- {sd:.4f} | {statistics.mean(g['sand']):.1f} | "
              f"{statistics.mean(g['keie']):.3f} | {statistics.mean(g['sec']):.0f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
