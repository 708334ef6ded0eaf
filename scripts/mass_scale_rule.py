#!/usr/bin/env python3
"""Issue 14's mass-scale rule on steady-state wear rates over seeds (docs/g65.md, "The quasi-static
limit"): the default mass scale is the largest one whose rate differs from the next smaller
one's by less than the statistical uncertainty.

Usage: scripts/mass_scale_rule.py [--by mass_scale|dt_factor] [--only KEY=VALUE ...]
                                  SWEEP_FOLDER|RECORD.csv [...]
Each folder holds a sweep.csv (`msdm run CASE --out FOLDER`). A .csv file given instead is a
record of finished runs with sweep.csv's columns (cases/g65/studies/records/): run folders do
not outlive the machine they ran on, a record does. Its `run_in_settled` column (yes, no or
unknown) stands in for `wear_rate_u_run_in` where the record kept only the flag. Rows are grouped by mass scale
(all rows must be one material, load, speed and dt factor) or, with `--by dt_factor`, by the
time step's factor (one material, load, speed and mass scale: the same rule under halving dt,
and no default is named). `--only mass_scale=250` keeps the rows whose column has that value
(a folder that also holds other scales). Per value it prints the seeds, their rates,
the mean, two standard errors of the mean and the one used:
- within: the runs' own batch-means standard errors, sqrt(sum u_stat^2) / n;
- between: the seeds' scatter, sd / sqrt(n) (two or more seeds);
- u: the larger of the two. A run's batch means see only its own passes; where seeds scatter
  more than that (a different grain-lattice registration wears a different scar), the seeds'
  scatter is the uncertainty of the scale's rate, and one seed alone cannot show it.
Then each scale against the next smaller: the difference, its uncertainty sqrt(u1^2 + u2^2),
their ratio, the smallest change the pair resolves (2 u over the pair's mean rate), and the
rule's outcome:
- does not hold: the difference is at least its uncertainty (the issue's rule);
- holds: the difference is below its uncertainty and the pair resolves a change of half the
  rate (RESOLVE below);
- unresolved: the difference is below an uncertainty too wide to resolve that. Seeds that fall
  into different wear regimes (a pit at the entry, or a torn surface) scatter so much that any
  difference "holds"; that says nothing about the mass scale. Such a step also prints the seeds
  per scale that would resolve it at the scatter measured (a seed's variance: the larger of the
  seeds' variance and the runs' mean u_stat^2; both scales as many seeds), where both scales
  have two or more.
The default is the largest scale whose step to the next smaller one holds.
u_run_in (a run whose run-in outlasts half of it) is a numerical share and not used here; the
count of such runs is shown.
"""
import csv
import math
import os
import statistics
import sys


# The largest relative change a pair may leave unresolved and still hold: the claims the suites
# judge rest on rates that differ by factors of 1.5 to 2 between neighbours (docs/g65.md), so a
# mass scale whose effect is not bounded below half the rate cannot support them.
RESOLVE = 0.5

KEYS = {"mass_scale": ("mass scale", "dt_factor"), "dt_factor": ("dt factor", "mass_scale")}


def column(row, key):
    # Sweeps written before the dt_factor column existed ran at the full step; any other
    # column must be there.
    value = row.get(key)
    if value in (None, ""):
        if key != "dt_factor":
            sys.exit(f"mass_scale_rule.py: a sweep.csv row has no {key} column")
        return 1.0
    return float(value)


def read_rows(folders, by, only):
    rows = []
    for folder in folders:
        path = folder if folder.endswith(".csv") else os.path.join(folder, "sweep.csv")
        if not os.path.isfile(path):
            what = "no such record" if path == folder else "a sweep's folder holds one"
            sys.exit(f"mass_scale_rule.py: {path} does not exist ({what})")
        with open(path, newline="") as f:
            rows.extend(csv.DictReader(f))
    for key, value in only:
        rows = [r for r in rows if key in r and column(r, key) == value]
    # A sweep interrupted mid-run lists its unfinished runs without a rate: left out, counted.
    unfinished = sum(1 for r in rows if not r.get("wear_rate"))
    rows = [r for r in rows if r.get("wear_rate")]
    if unfinished:
        print(f"({unfinished} unfinished run{'s' if unfinished > 1 else ''} left out)")
    if not rows:
        sys.exit("mass_scale_rule.py: no runs in " + ", ".join(folders))
    held = KEYS[by][1]
    points = {(r["material"], r["load_N"], r["speed_m_s"], column(r, held)) for r in rows}
    if len(points) != 1:
        sys.exit(f"mass_scale_rule.py: the runs are of {len(points)} material/load/speed/"
                 f"{held} points; give folders of one point")
    return rows


def run_in_settled(row):
    # True, False, or None where a record kept only "unknown". A sweep.csv always has the share
    # (empty, as before, counts as settled); a record without it has the flag.
    if "wear_rate_u_run_in" in row:
        return float(row["wear_rate_u_run_in"] or 0.0) == 0.0
    flag = row.get("run_in_settled", "")
    if flag not in ("yes", "no", "unknown"):
        sys.exit(f"mass_scale_rule.py: run {row.get('run', '?')} has neither wear_rate_u_run_in "
                 f"nor run_in_settled (yes, no or unknown), got '{flag}'")
    return {"yes": True, "no": False, "unknown": None}[flag]


def by_scale(rows, by):
    scales = {}
    for r in rows:
        scales.setdefault(column(r, by), []).append(r)
    out = []
    for scale in sorted(scales, reverse=True):
        runs = sorted(scales[scale], key=lambda r: int(r["seed"]))
        rates = [float(r["wear_rate"]) for r in runs]
        u_stats = [float(r["wear_rate_u_stat"] or 0.0) for r in runs]
        n = len(rates)
        within = math.sqrt(sum(u * u for u in u_stats)) / n
        between = statistics.stdev(rates) / math.sqrt(n) if n > 1 else float("nan")
        u = within if n == 1 else max(within, between)
        # One seed's variance, to project how u falls with more seeds: the seeds' scatter or,
        # where the runs' own errors are larger, those.
        seed_var = (max(statistics.variance(rates), statistics.fmean(x * x for x in u_stats))
                    if n > 1 else float("nan"))
        settled = [run_in_settled(r) for r in runs]
        out.append({"scale": scale, "seeds": [int(r["seed"]) for r in runs], "rates": rates,
                    "mean": statistics.fmean(rates), "within": within, "between": between,
                    "u": u, "seed_var": seed_var, "unsettled": settled.count(False), "unknown": settled.count(None)})
    return out


def seeds_to_resolve(a, b, pair_mean):
    """Seeds per scale at which 2 u falls to RESOLVE of the pair's mean, u^2 = (var_a + var_b) / n;
    None where a scale has one seed (no scatter measured) or the rates are zero."""
    if math.isnan(a["seed_var"]) or math.isnan(b["seed_var"]) or pair_mean <= 0.0:
        return None
    return math.ceil((2.0 / (RESOLVE * pair_mean)) ** 2 * (a["seed_var"] + b["seed_var"]))


def step(a, b):
    """One scale against the next smaller: difference, its uncertainty, the smallest relative
    change the pair resolves at 95 %, the rule's outcome and, for an unresolved step, the seeds
    per scale that would resolve it."""
    diff = abs(a["mean"] - b["mean"])
    u = math.hypot(a["u"], b["u"])
    pair_mean = 0.5 * (a["mean"] + b["mean"])
    resolves = 2.0 * u / pair_mean if pair_mean > 0.0 else math.inf
    if diff >= u:
        return diff, u, resolves, "does not hold", None
    if resolves <= RESOLVE:
        return diff, u, resolves, "holds", None
    return diff, u, resolves, "unresolved", seeds_to_resolve(a, b, pair_mean)


def main(folders, by, only):
    rows = read_rows(folders, by, only)
    scales = by_scale(rows, by)
    r0 = rows[0]
    name, held = KEYS[by]
    print(f"{r0['material']} at {float(r0['load_N']):g} N and {float(r0['speed_m_s']):g} m/s, "
          f"{KEYS[held][0]} {column(r0, held):g}, {len(rows)} runs")
    print()
    print(f"| {name} | seeds | rates (mm^3/m) | mean | within | between | u | runs unsettled |")
    print("|---|---|---|---|---|---|---|---|")
    for s in scales:
        between = "-" if math.isnan(s["between"]) else f"{s['between']:.3f}"
        print(f"| {s['scale']:g} | {', '.join(map(str, s['seeds']))} | "
              f"{', '.join(f'{x:.3f}' for x in s['rates'])} | {s['mean']:.3f} | "
              f"{s['within']:.3f} | {between} | {s['u']:.3f} | {s['unsettled']}"
              f"{f' ({unknown} unknown)' if (unknown := s['unknown']) else ''} |")
    print()
    print(f"| {name} -> next smaller | difference | its uncertainty | ratio | resolves | rule | "
          "seeds per scale to resolve |")
    print("|---|---|---|---|---|---|---|")
    default = None
    outcomes = []
    needed = []
    for a, b in zip(scales, scales[1:]):
        diff, u, resolves, outcome, seeds = step(a, b)
        outcomes.append(outcome)
        if seeds is not None:
            needed.append(seeds)
        if outcome == "holds" and default is None:
            default = a["scale"]
        print(f"| {a['scale']:g} -> {b['scale']:g} | {diff:.3f} | {u:.3f} | {diff / u:.2f} | "
              f"{resolves:.0%} | {outcome} | {'-' if seeds is None else seeds} |")
    print()
    if by == "dt_factor":
        if outcomes:
            a, b = scales[-2], scales[-1]
            print(f"invariance under the last halving ({a['scale']:g} -> {b['scale']:g}): "
                  f"{outcomes[-1]}")
        return
    if default is None:
        why = "no step holds"
        if "unresolved" in outcomes:
            why = "a step unresolved: more seeds needed"
            if needed:
                why += f", about {max(needed)} per scale at the scatter measured"
        print(f"default: none of the measured scales ({why})")
    else:
        print(f"default: {default:g} (the largest scale within its uncertainty of the next smaller)")


if __name__ == "__main__":
    args = sys.argv[1:]
    by = "mass_scale"
    if args[:1] == ["--by"]:
        if len(args) < 2 or args[1] not in KEYS:
            sys.exit(f"mass_scale_rule.py: --by takes one of {', '.join(KEYS)}")
        by, args = args[1], args[2:]
    only = []
    while args[:1] == ["--only"]:
        key, sep, value = args[1].partition("=") if len(args) > 1 else ("", "", "")
        try:
            only.append((key, float(value)))
        except ValueError:
            sep = ""
        if not sep or not key:
            sys.exit("mass_scale_rule.py: --only takes KEY=NUMBER, e.g. --only mass_scale=250")
        args = args[2:]
    if not args:
        sys.exit(__doc__)
    main(args, by, only)
