#!/usr/bin/env python3
"""One Markdown row per finished run of a rubber-wheel sweep: its steady rate and flags, run-in,
first worn pass, worn sites, where they lie and the sand's damage (docs/g65.md, the per-run
tables of "The quasi-static limit").

Usage: scripts/run_rows.py SWEEP_FOLDER [RUN ...] [--beyond-column C]

SWEEP_FOLDER holds sweep.csv and runs/<run>/ (`msdm run CASE --out SWEEP_FOLDER`). Without RUN
names every finished run of sweep.csv is listed, in its order. The rate is the steady-state one
with its standard uncertainty u_stat, flagged "not stationary" when the estimator's drift test
fails and "run-in not settled" when its run-in is longer than half the run (then with the run-in
it cut and the rate's u_run_in). The first worn pass is the first row of passes.csv that lost a
specimen site; the worn sites from column C on (default 40; column 0 is where the grains enter)
are counted from final.vtu by scripts/worn_columns.py, and tell a run that tore its surface along
the contact from one that wore only the pit where the grains are first loaded. Unfinished runs
(no wear_rate in sweep.csv, or no summary.json: a run being extended) are left out and counted.
Standard library only.
"""

import argparse
import csv
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import worn_columns  # noqa: E402  (a sibling script, imported for its final.vtu reader)


def worn_from_column(run_folder, first_column):
    """Worn specimen sites in columns first_column and beyond, from final.vtu."""
    return sum(worn_columns.worn_by_column(run_folder)[0][first_column:])


def first_worn_pass(passes_csv):
    with open(passes_csv, newline="") as f:
        for row in csv.DictReader(f):
            if int(row["worn_sites"]) > 0:
                return row["pass"]
    return "-"


def row(folder, sweep_row, first_column):
    run_folder = folder / "runs" / sweep_row["run"]
    rate = json.loads((run_folder / "summary.json").read_text())["wear_rate"]
    flags = []
    if not rate.get("stationary", True):
        flags.append("not stationary")
    u_run_in = float(sweep_row.get("wear_rate_u_run_in") or 0.0)
    if u_run_in > 0.0:
        flags.append(f"run-in not settled: MSER cuts {rate['late_run_in_passes']} of "
                     f"{rate['passes']}, u_run_in {u_run_in:.3f}")
    flagged = f" ({'; '.join(flags)})" if flags else ""
    return (f"| {sweep_row['run']} | {float(sweep_row['wear_rate']):.3f} +- "
            f"{float(sweep_row['wear_rate_u_stat']):.3f}{flagged} | {rate['run_in_passes']} | "
            f"{first_worn_pass(run_folder / 'passes.csv')} | {sweep_row['worn_sites']} | "
            f"{worn_from_column(run_folder, first_column)} | "
            f"{float(sweep_row['mean_sand_damage_pct']):.1f} % | "
            f"{float(sweep_row['seconds']):.0f} |")


def fail(message):
    print(f"run_rows.py: {message}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep_folder", type=Path)
    parser.add_argument("runs", nargs="*", help="run names (default: every finished run)")
    parser.add_argument("--beyond-column", type=int, default=40, metavar="C",
                        help="count the worn sites from this column on (default 40)")
    opts = parser.parse_args(argv[1:])
    sweep_csv = opts.sweep_folder / "sweep.csv"
    if not sweep_csv.exists():
        fail(f"{sweep_csv} does not exist: give a folder written by `msdm run CASE --out`")
    with open(sweep_csv, newline="") as f:
        rows = {r["run"]: r for r in csv.DictReader(f)}
    unknown = [name for name in opts.runs if name not in rows]
    if unknown:
        fail(f"{sweep_csv}: no run named {', '.join(unknown)} (runs: {', '.join(rows)})")
    names = opts.runs or list(rows)
    # A row of a run being extended keeps its earlier wear while its summary.json is away.
    finished = [name for name in names if rows[name]["wear_rate"]
                and (opts.sweep_folder / "runs" / name / "summary.json").exists()]
    if len(finished) < len(names):
        left = len(names) - len(finished)
        print(f"({left} unfinished run{'s' if left > 1 else ''} left out)")
    c = opts.beyond_column
    print(f"| run | steady rate (mm^3/m), +- u_stat | run-in (passes) | first worn pass "
          f"| worn sites | worn from column {c} on | mean sand damage | s |")
    print("|---|---|---|---|---|---|---|---|")
    for name in finished:
        print(row(opts.sweep_folder, rows[name], c))


if __name__ == "__main__":
    main(sys.argv)
