#!/usr/bin/env python3
"""Where along the specimen a rubber-wheel run wore: worn specimen sites per band of columns.

Usage: scripts/worn_columns.py RUN_FOLDER [BAND_COLUMNS] [--centre N]

Reads RUN_FOLDER/final.vtu (the zlib-compressed, appended layout msdm writes) and
RUN_FOLDER/summary.json (for the specimen's width and spacing), and prints, for each band of
BAND_COLUMNS columns (default 20), the specimen sites no longer active at the end of the run
and the deepest of them (rows below the top row; -1: none worn). Column 0 is where the grains
enter.
--centre N also prints the worn sites in the central N columns, which is how a specimen that
spans the contact is compared with a window of N columns cut from its middle (docs/g65.md,
"The window's entry against a specimen that spans the contact"). Standard library only.
"""

import argparse
import json
import re
import struct
import sys
import zlib
from pathlib import Path

_TYPES = {"Float64": "d", "Int32": "i", "Int64": "q", "UInt8": "B"}


def _appended_arrays(path):
    raw = path.read_bytes()
    head_end = raw.index(b"<AppendedData")
    head = raw[:head_end].decode("utf-8", "replace")
    data_start = raw.index(b"_", head_end) + 1
    arrays = {}
    for m in re.finditer(r"<DataArray ([^>]*)>", head):
        attrs = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        if attrs.get("format") != "appended" or attrs.get("type") not in _TYPES:
            continue
        at = data_start + int(attrs["offset"])
        nblocks = struct.unpack_from("<I", raw, at)[0]
        sizes = struct.unpack_from("<%dI" % (3 + nblocks), raw, at)
        comp = sizes[3:]
        pos = at + 4 * (3 + nblocks)
        payload = b""
        for c in comp:
            payload += zlib.decompress(raw[pos : pos + c])
            pos += c
        code = _TYPES[attrs["type"]]
        n = len(payload) // struct.calcsize(code)
        values = struct.unpack("<%d%s" % (n, code), payload)
        ncomp = int(attrs.get("NumberOfComponents", "1"))
        if ncomp > 1:
            values = [values[k : k + ncomp] for k in range(0, n, ncomp)]
        arrays[attrs["Name"]] = values
    return arrays


def _specimen(folder):
    summary = json.loads((folder / "summary.json").read_text())
    return int(summary["lattice"]["specimen_sites"][0]), float(summary["lattice"]["spacing_m"])


def worn_by_column(folder):
    """Worn specimen sites per column of final.vtu (column 0 where the grains enter), the
    deepest worn row of each (-1: none) and the worn sites of the absorbing layers."""
    nx, spacing_m = _specimen(folder)
    a = _appended_arrays(folder / "final.vtu")
    # Specimen sites are body 0, the absorbing layers' sites included, and "Points" holds the
    # reference positions; the layers are as wide on both sides, so the specimen's own columns
    # are the middle nx of all body-0 columns.
    specimen = [(p[0], p[1], active) for p, body, active in zip(a["Points"], a["body"], a["active"])
                if body == 0]
    x0 = min(x for x, _, _ in specimen)
    y_top = max(y for _, y, _ in specimen)
    columns = round((max(x for x, _, _ in specimen) - x0) / spacing_m) + 1
    layer = (columns - nx) // 2
    worn = [0] * nx
    deepest = [-1] * nx
    worn_in_layers = 0
    for x, y, active in specimen:
        if active:
            continue
        c = round((x - x0) / spacing_m) - layer
        if 0 <= c < nx:
            worn[c] += 1
            deepest[c] = max(deepest[c], round((y_top - y) / spacing_m))
        else:
            worn_in_layers += 1
    return worn, deepest, worn_in_layers


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_folder", type=Path, help="a rubber-wheel run's folder")
    parser.add_argument("band", type=int, nargs="?", default=20, help="columns per band")
    parser.add_argument("--centre", type=int, metavar="N",
                        help="also the worn sites in the central N columns")
    opts = parser.parse_args(argv[1:])
    folder, band, centre = opts.run_folder, opts.band, opts.centre
    worn, deepest, worn_in_layers = worn_by_column(folder)
    nx = len(worn)
    print(f"{folder}: {nx} columns, {sum(worn)} worn specimen sites"
          f" ({worn_in_layers} more in the absorbing layers beside it)")
    print("first_column,last_column,worn_sites,deepest_row_below_top")
    for c0 in range(0, nx, band):
        c1 = min(c0 + band, nx)
        print(f"{c0},{c1 - 1},{sum(worn[c0:c1])},{max(deepest[c0:c1])}")
    if centre:
        c0 = (nx - centre) // 2
        print(f"central {centre} columns ({c0}-{c0 + centre - 1}): "
              f"{sum(worn[c0:c0 + centre])} worn sites")


if __name__ == "__main__":
    main(sys.argv)
