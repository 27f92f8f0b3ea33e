#!/usr/bin/env python3
"""Holds the Cortex-M4F build of the device library to docs/firmware.md's budget table.

Reads arm-none-eabi-size of the library, the symbols it needs from outside (none may come from libc
or libgcc), the call graphs GCC wrote (-fcallgraph-info=su: no function may reach itself, and the
deepest stack of each entry point, without the port's own frames, is summed along its calls) and the
size of a ldvd_device. Prints a table of each measure against its budget; exit 1 when one is over,
or when the table's own "measured" column says another figure (the page and the build cannot drift).

Usage: check_target.py BUILD_DIR DOC   (BUILD_DIR: the target build, DOC: docs/firmware.md)
"""
import glob
import os
import re
import subprocess
import sys


def budget_table(doc):
    """The rows of the table under '## Budget': {measure: (budget, the measure the table states)}."""
    rows, inside = {}, False
    for line in open(doc, encoding="utf-8"):
        if line.startswith("## "):
            inside = line.strip() == "## Budget"
            continue
        m = re.match(r"^\| `([a-z_]+)` \| [^|]+ \| (\d+) \| (\d+)", line) if inside else None
        if m:
            rows[m.group(1)] = (int(m.group(2)), int(m.group(3)))
    if not rows:
        sys.exit(f"check_target: no budget table under '## Budget' in {doc}")
    return rows


def library_sizes(build):
    out = subprocess.run(["arm-none-eabi-size", "-t", os.path.join(build, "libldvd.a")],
                         check=True, capture_output=True, text=True).stdout
    text, data, bss = (int(x) for x in out.strip().splitlines()[-1].split()[:3])
    return text, data + bss


def outside_symbols(build):
    out = subprocess.run(["arm-none-eabi-nm", os.path.join(build, "libldvd.a")],
                         check=True, capture_output=True, text=True).stdout
    defined = {l.split()[-1] for l in out.splitlines() if re.match(r"^[0-9a-f]+ [TDRB] ", l)}
    needed = {l.split()[-1] for l in out.splitlines() if re.match(r"^\s+U ", l)}
    return sorted(needed - defined)


def call_graph(build):
    """Frames {function: bytes} and calls {function: set(callees)} of every object's .ci file."""
    frames, calls = {}, {}
    files = glob.glob(os.path.join(build, "CMakeFiles", "ldvd.dir", "**", "*.ci"), recursive=True)
    if not files:
        sys.exit("check_target: no call graph (.ci) in the build: was it built with -fcallgraph-info=su?")
    for f in files:
        for line in open(f, encoding="utf-8"):
            node = re.match(r'node: \{ title: "([^"]+)" label: "[^"]*\\n(\d+) bytes \((static|dynamic[^)]*)\)', line)
            if node:
                if node.group(3) != "static":
                    sys.exit(f"check_target: {node.group(1)} has a stack of {node.group(3)} size")
                frames[short(node.group(1))] = int(node.group(2))
            edge = re.match(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', line)
            if edge:
                calls.setdefault(short(edge.group(1)), set()).add(short(edge.group(2)))
    return frames, calls


def short(title):
    return title.rsplit(":", 1)[-1]


def deepest(function, frames, calls, path):
    """The deepest stack from function down; raises on a cycle (recursion)."""
    if function in path:
        raise RecursionError(" -> ".join(path + [function]))
    below = [deepest(c, frames, calls, path + [function]) for c in calls.get(function, ()) if c != "__indirect_call"]
    return frames.get(function, 0) + max(below, default=0)


def state_size(build):
    objects = glob.glob(os.path.join(build, "CMakeFiles", "state_probe.dir", "**", "*.obj"), recursive=True)
    out = subprocess.run(["arm-none-eabi-nm", "-S", objects[0]], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if parts[-1] == "ldvd_state_probe":
            return int(parts[1], 16)
    sys.exit("check_target: no ldvd_state_probe in the probe object")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    build, doc = sys.argv[1:]
    budget = budget_table(doc)
    text, ram = library_sizes(build)
    frames, calls = call_graph(build)
    entries = sorted(f for f in frames if f.startswith("ldvd_") and not f.startswith("ldvd_fifo"))
    try:
        stacks = {e: deepest(e, frames, calls, []) for e in entries}
    except RecursionError as cycle:
        print(f"FAIL: recursion: {cycle}")
        return 1
    worst = max(stacks, key=stacks.get)
    measured = {"text": text, "data_bss": ram, "stack": stacks[worst], "state": state_size(build)}
    failed = False
    unknown = sorted(set(budget) - set(measured))
    missing = sorted(set(measured) - set(budget))
    if unknown or missing:
        print(f"FAIL: the budget table's measures are {sorted(budget)}; this check measures {sorted(measured)}")
        return 1
    print(f"{'measure':<10} {'bytes':>6} {'budget':>7}")
    for name, value in measured.items():
        limit, stated = budget[name]
        over = value > limit
        failed |= over
        print(f"{name:<10} {value:>6} {limit:>7}{'  OVER' if over else ''}")
        if stated != value:
            print(f"FAIL: {doc} states {stated} bytes of {name}, measured {value}: bring its table up to date")
            failed = True
    print(f"deepest stack: {worst} ({stacks[worst]} bytes, and the port's call)")
    outside = outside_symbols(build)
    if outside:
        print("FAIL: the library needs symbols from outside it: " + ", ".join(outside))
        failed = True
    else:
        print("outside symbols: none (no libc, no libgcc)")
    print("no recursion")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
