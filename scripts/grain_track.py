#!/usr/bin/env python3
"""Where a run's grain went in its movie pass, frame by frame, and whether the wheel pressed it
(docs/g65.md, "Grains caught in the entry's pit").

Usage: scripts/grain_track.py RUN_FOLDER

Reads RUN_FOLDER/movie/*.vtu (the frames `output.movie_pass` writes), RUN_FOLDER/final.vtu
(reference positions by site) and RUN_FOLDER/summary.json (specimen width, spacing, the Hertz
half-width), and prints one CSV row per frame: the frame's step in the pass, the grain's sites,
its centre's column (0 where the grains enter), and the engine's depth-limit test
(`worn_surface_y` in msdm/src/wear.cpp) redone from the frame: the load reference, the mean of
the topmost remaining site's reference height over the specimen columns within the Hertz
half-width of the grain's centre, and how far the mean height of the grain's top remaining row
is above it, both in spacings (the reference counted down from the original top). "pressed" is
yes where that is not negative: the wheel loads the grain there. A run without a movie is
exit 2. Standard library only.
"""

import argparse
import json
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import worn_columns  # noqa: E402  (the appended-VTU reader)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_folder", type=Path, help="a rubber-wheel run's folder")
    folder = parser.parse_args(argv[1:]).run_folder
    frames = sorted((folder / "movie").glob("pass*_*.vtu"))
    if not frames:
        print(f"grain_track.py: {folder / 'movie'} holds no frames (run with output.movie_pass)",
              file=sys.stderr)
        return 2
    summary = json.loads((folder / "summary.json").read_text())
    nx = int(summary["lattice"]["specimen_sites"][0])
    l0 = float(summary["lattice"]["spacing_m"])
    half_width = float(summary["wheel"]["hertz_half_width_m"])
    ref = worn_columns._appended_arrays(folder / "final.vtu")
    # Reference positions by site: final.vtu's points are the reference lattice.
    X = {s: p[0] for s, p in zip(ref["site_id"], ref["Points"])}
    Y = {s: p[1] for s, p in zip(ref["site_id"], ref["Points"])}
    specimen_ids = [s for s, b in zip(ref["site_id"], ref["body"]) if b == 0]
    x0 = min(X[s] for s in specimen_ids)
    y_top = max(Y[s] for s in specimen_ids)
    columns = round((max(X[s] for s in specimen_ids) - x0) / l0) + 1
    layer = (columns - nx) // 2  # the absorbing layers are as wide on both sides
    print("step_in_pass,grain_sites,centre_column,reference_rows_below_top,"
          "top_row_above_reference_spacings,pressed")
    for f in frames:
        step = int(re.search(r"_(\d+)\.vtu$", f.name).group(1))
        a = worn_columns._appended_arrays(f)
        tops = {}
        grain = []
        for s, b, p in zip(a["site_id"], a["body"], a["Points"]):
            if b == 0:
                c = round((X[s] - x0) / l0) - layer
                if 0 <= c < nx:
                    tops[c] = max(tops.get(c, -1e300), Y[s])
            else:
                grain.append((s, p))
        if not grain:
            print(f"{step},0,,,,")
            continue
        xc = sum(p[0] for _, p in grain) / len(grain)
        top_y = max(Y[s] for s, _ in grain)
        top_row = [p[1] for s, p in grain if Y[s] == top_y]
        yc = sum(top_row) / len(top_row)
        # The engine's rule: columns whose reference x is within the half-width of the grain's
        # centre; none there: the nearest column.
        near = [c for c in tops if abs(x0 + (c + layer) * l0 - xc) <= half_width]
        if not near:
            near = [min(tops, key=lambda c: abs(x0 + (c + layer) * l0 - xc))]
        reference = sum(tops[c] for c in near) / len(near)
        above = (yc - reference) / l0
        print(f"{step},{len(grain)},{(xc - x0) / l0 - layer:.2f},{(y_top - reference) / l0:.2f},"
              f"{above:.2f},{'yes' if above >= 0 else 'no'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
