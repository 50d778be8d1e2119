#!/usr/bin/env python3
"""The memory estimates of apps/common/memory.hpp against the peak each app measures.

For each scene, one run large enough that its data (not the code and libraries) is most of the
memory, and one tiny run of the same app for the base (the slides on one floor, --seeds 1): the
growth of the measured peak (summary.json memory.peak_bytes, getrusage) from the tiny run to the
large one must be within 35 % of the growth of the estimate. 35 %: the estimates are per-item costs measured at other
sizes; between sizes a std::vector that doubles its capacity, the allocator's page rounding and
the static solve's fill (n log n, not n) move the per-item cost by up to about 20 %.
Then a run whose estimate is above --max-memory is refused up front: exit 2, the option named,
nothing written.

Usage: memory_estimates.py BUILD_DIR WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys

# (app, large run, tiny run of the same code paths)
CASES = [
    ("ex3_micro", ["--rows", "300", "--cols", "300", "--circles", "600", "--t-end", "0.01", "--seeds", "1"],
     ["--t-end", "0.01", "--seeds", "1"]),
    ("ex3_micro", ["--circles", "1000000", "--t-end", "0.01", "--seeds", "1"], ["--t-end", "0.01", "--seeds", "1"]),
    ("bonus1_slide3d", ["--rows", "40", "--cols", "40", "--layers", "40", "--circles", "60", "--floor-depth", "60",
                        "--t-end", "0.05", "--seeds", "1"], ["--t-end", "0.05", "--seeds", "1"]),
    ("bonus1_slide3d", ["--rows", "4", "--cols", "4", "--layers", "4", "--circles", "1500", "--floor-depth", "1500",
                        "--t-end", "0.05", "--seeds", "1"],
     ["--rows", "4", "--cols", "4", "--layers", "4", "--t-end", "0.05", "--seeds", "1"]),
    ("bonus2_marble", ["--n", "61", "--t-end", "0.01"], ["--n", "5", "--t-end", "0.01", "--marble-radius", "0.1"]),
    ("bonus2_marble", ["--n", "301", "--no-static", "--t-end", "0.01"], ["--n", "5", "--no-static", "--t-end", "0.01",
                                                                         "--marble-radius", "0.1"]),
    ("bonus3_gas", ["--particles", "300000", "--part", "b", "--volume-factor", "1.01", "--samples", "1",
                    "--wall-speed", "3000"],
     ["--particles", "1", "--part", "b", "--volume-factor", "1.01", "--samples", "1", "--wall-speed", "3000"]),
]


def memory(build, work, app, args):
    out = os.path.join(work, "run")
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.run([os.path.join(build, app)] + args + ["--out", out], capture_output=True, text=True)
    # 3: the run ended as planned but its answer is untrusted or missing (these runs are far too
    # short to measure anything); its summary, with the memory, is whole.
    if p.returncode not in (0, 3):
        sys.exit(f"FAIL: {app} {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        m = json.load(f)["memory"]
    return m["estimate_bytes"], m["peak_bytes"]


def main():
    build, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    failed = 0
    for app, large, tiny in CASES:
        e1, p1 = memory(build, work, app, large)
        e0, p0 = memory(build, work, app, tiny)
        ratio = (p1 - p0) / (e1 - e0)
        ok = abs(ratio - 1.0) <= 0.35
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {app} {' '.join(large)}: estimate +{(e1 - e0) / 1e6:.1f} MB, "
              f"measured +{(p1 - p0) / 1e6:.1f} MB (ratio {ratio:.2f}, allowed 0.65-1.35)")
    out = os.path.join(work, "refused")
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.run([os.path.join(build, "bonus3_gas"), "--particles", "1000000", "--max-memory", "0.1",
                        "--out", out], capture_output=True, text=True)
    refused = (p.returncode == 2 and "option --particles: the run needs about" in p.stderr and
               "--max-memory" in p.stderr and not os.path.exists(out))
    failed += not refused
    print(f"{'ok  ' if refused else 'FAIL'} bonus3_gas --particles 1000000 --max-memory 0.1: exit {p.returncode}, "
          f"{p.stderr.strip()}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
