#!/usr/bin/env python3
"""Adds a sweep's finished runs to a record of finished runs (cases/g65/studies/records/), so
their numbers outlive the run folders and are copied by a script, never typed.

Usage: scripts/record_runs.py RECORD.csv SWEEP_FOLDER --study STUDY [--tag TAG] [--date DATE]

SWEEP_FOLDER holds the sweep.csv `msdm run CASE --out SWEEP_FOLDER` writes (rewritten as each
run finishes). Each finished run (one with a wear rate and a runs/<run>/summary.json: a run
being extended keeps its earlier row until it is done) that the record does not yet hold is
appended as a row named TAG-RUN (TAG: STUDY's file name without .toml unless given), with
STUDY as written (the case file, and any edit of it the runs were made with), DATE (default:
today, UTC) as `recorded`, and `run_in_settled` yes or no from the run's `wear_rate_u_run_in`
(0 or empty: settled). A row of that name already in the record is left as it is, so the same
command can be run after every finished run; the rows printed are the ones added. A record
that does not exist is created with the columns below. Standard library only.
"""
import argparse
import csv
import datetime
import os
import sys

COLUMNS = ["run", "study", "recorded", "material", "hardness_HRC", "load_N", "speed_m_s", "seed",
           "mass_scale", "dt_factor", "wear_rate", "wear_rate_u_stat", "run_in_settled",
           "worn_sites", "sand_damage_pct"]
# Copied from sweep.csv as written (its own digits), under the record's name where they differ.
FROM_SWEEP = {"material": "material", "hardness_HRC": "hardness_HRC", "load_N": "load_N",
              "speed_m_s": "speed_m_s", "seed": "seed", "mass_scale": "mass_scale",
              "dt_factor": "dt_factor", "wear_rate": "wear_rate",
              "wear_rate_u_stat": "wear_rate_u_stat", "worn_sites": "worn_sites",
              "sand_damage_pct": "mean_sand_damage_pct"}


def fail(message):
    sys.exit(f"record_runs.py: {message}")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("record", help="the record file (created if absent)")
    parser.add_argument("sweep_folder", help="a sweep's output folder, holding sweep.csv")
    parser.add_argument("--study", required=True, help="the study's case file, as it was run")
    parser.add_argument("--tag", help="the rows' name prefix (default: the study's file stem)")
    parser.add_argument("--date", default=datetime.datetime.now(datetime.timezone.utc)
                        .date().isoformat(), help="the recorded date (default: today)")
    opts = parser.parse_args(argv[1:])
    sweep = os.path.join(opts.sweep_folder, "sweep.csv")
    if not os.path.isfile(sweep):
        fail(f"{sweep} does not exist (a sweep's folder holds one)")
    tag = opts.tag or os.path.splitext(os.path.basename(opts.study.split()[0]))[0]
    with open(sweep, newline="") as f:
        runs = list(csv.DictReader(f))
    missing = [c for c in list(FROM_SWEEP.values()) + ["run", "wear_rate_u_run_in"]
               if runs and c not in runs[0]]
    if missing:
        fail(f"{sweep} has no column {', '.join(missing)}")
    held = set()
    if os.path.isfile(opts.record):
        with open(opts.record, newline="") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames != COLUMNS:
                fail(f"{opts.record}: columns {reader.fieldnames}, expected {COLUMNS}")
            held = {row["run"] for row in reader}
    added = []
    for r in runs:
        name = f"{tag}-{r['run']}"
        # A run being extended keeps its earlier row in sweep.csv while its summary.json is away.
        finished = os.path.isfile(os.path.join(opts.sweep_folder, "runs", r["run"], "summary.json"))
        if not r["wear_rate"] or not finished or name in held:
            continue
        row = {k: r[v] for k, v in FROM_SWEEP.items()}
        row.update(run=name, study=opts.study, recorded=opts.date,
                   run_in_settled="yes" if float(r["wear_rate_u_run_in"] or 0.0) == 0.0 else "no")
        added.append(row)
    new_file = not os.path.isfile(opts.record)
    with open(opts.record, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        if new_file:
            writer.writeheader()
        writer.writerows(added)
    for row in added:
        print(f"added {row['run']}: rate {row['wear_rate']} +- {row['wear_rate_u_stat']}, "
              f"{row['worn_sites']} worn sites")
    print(f"{len(added)} run{'s' if len(added) != 1 else ''} added to {opts.record}")


if __name__ == "__main__":
    main(sys.argv)
