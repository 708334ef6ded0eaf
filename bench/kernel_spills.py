#!/usr/bin/env python3
"""Spills in the bond kernels' vector loops (issue 18: "vectorise without spills").

Disassembles bond_kernels.cpp.o, finds in each slot_chunk_default<Symmetric, NL, Thesis, Unlike>
instantiation the loop that holds its first packed square root (the vector loop of bond_block,
from the backward jump's target to the jump), and counts in it the vector stores to the stack
(spills) and the stack reads (spilled values or loop constants reloaded for want of registers).
NL: 1 one class (loop constants), 2-4 a mixed run's classes by selects, 0 gathered per bond.
Usage: bench/kernel_spills.py BUILD_DIR
"""
import argparse
import pathlib
import re
import subprocess
import sys


def loops(obj):
    dis = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C", str(obj)],
                         capture_output=True, text=True, check=True).stdout
    for f in re.split(r"\n(?=[0-9a-f]+ <)", dis):
        head = re.match(r"[0-9a-f]+ <(.*)>:", f)
        if not head or "slot_chunk_default<" not in head.group(1):
            continue
        name = re.search(r"slot_chunk_default<([^>]*)>", head.group(1)).group(1)
        insns = []
        for line in f.split("\n")[1:]:
            m = re.match(r"\s*([0-9a-f]+):\s+(.*)", line)
            if m:
                insns.append((int(m.group(1), 16), m.group(2)))
        roots = [a for a, i in insns if "vsqrtpd" in i]
        if not roots:
            yield name, None
            continue
        first = roots[0]
        span = None
        for a, i in insns:
            j = re.match(r"j\w+\s+([0-9a-f]+)", i)
            if a > first and j and int(j.group(1), 16) < first:
                span = (int(j.group(1), 16), a)
                break
        body = [i for a, i in insns if span and span[0] <= a <= span[1]]
        stores = sum(1 for i in body if re.match(r"vmov\w*\s+%[xyz]mm\d+,.*\((%rsp|%rbp)\)", i))
        reads = sum(1 for i in body if re.search(r"\((%rsp|%rbp)\),%[xyz]mm", i))
        yield name, (len(body), stores, reads)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("build", help="the build folder (holds msdm/.../bond_kernels.cpp.o)")
    a = p.parse_args()
    objs = sorted(pathlib.Path(a.build, "msdm").rglob("bond_kernels.cpp.o"))
    if not objs:
        sys.exit(f"{a.build}: no bond_kernels.cpp.o (build first)")
    print("kernel <Symmetric, NL, Thesis, Unlike> | loop instructions | spill stores | stack reads")
    for name, r in loops(objs[0]):
        print(f"  {name:24s} " + ("no packed sqrt: NOT vectorised" if r is None
                                   else f"{r[0]:4d} | {r[1]:3d} | {r[2]:3d}"))


if __name__ == "__main__":
    main()
