#!/usr/bin/python3
"""Runs every app's default run (and a few variants) with two builds and compares their outputs.

Usage: tools/compare_runs.py OLD_BUILD NEW_BUILD [--work DIR] [--only APP...]

OLD_BUILD and NEW_BUILD are folders holding the apps (a build folder). Each run writes to
DIR/old/<run> and DIR/new/<run> (DIR defaults to a fresh temporary folder). Then, per run:
  - every CSV file present in both is compared byte for byte;
  - summary.json is compared value by value at every key path (the order of keys does not
    count; run times, which differ from run to run, are left out);
  - files, keys and values present in one run only are listed.
It prints one block per run and a last line "same answers" or "N differences"; the exit code is
0 when the answers are the same (keys only moved or renamed count as differences and are listed,
so a change to the summary's layout shows here and can be written into docs/changes.md).

Exit codes: 0 same answers; 1 differences; 2 bad arguments or an app that failed to run.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

# The runs: a name, the app, its arguments. Fast (seconds each), covering every app's parts.
RUNS = [
    ("ex1", "ex1_random", []),
    ("ex2", "ex2_spring", []),
    ("ex3", "ex3_micro", []),
    ("ex3_v7", "ex3_micro", ["--v0", "7"]),
    ("ex3_sweep", "ex3_micro", ["--sweep", "--surfaces", "3", "--threads", "1"]),
    ("ex4", "ex4_macro", []),
    ("bonus1", "bonus1_slide3d", []),
    ("bonus1_cylinders", "bonus1_slide3d", ["--floor", "cylinders"]),
    ("bonus2", "bonus2_marble", []),
    ("bonus3", "bonus3_gas", ["--sweep-speeds", "20,40"]),
]

# Keys whose values measure the machine (wall-clock times and what derives from them, the peak
# memory): never compared.
TIMING_KEYS = {"wall_seconds", "draw_ms_per_frame", "encode_ms_per_frame", "pipe_ms_per_frame", "worker_ms_per_frame",
               "wait_ms_total", "finish_ms", "share_of_run_on_simulation_thread", "peak_bytes"}


def flatten(value, path="", out=None):
    """{'a': {'b': 1}} -> {'a.b': 1}; list items by index: 'a[0].b'."""
    out = {} if out is None else out
    if isinstance(value, dict):
        for k, v in value.items():
            if k in TIMING_KEYS:
                continue
            flatten(v, "%s.%s" % (path, k) if path else k, out)
    elif isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        for i, v in enumerate(value):
            flatten(v, "%s[%d]" % (path, i), out)
    else:
        out[path] = value
    return out


def run(build, app, args, out):
    exe = os.path.join(build, app)
    if not os.access(exe, os.X_OK):
        sys.stderr.write("compare_runs.py: no app %s\n" % exe)
        sys.exit(2)
    p = subprocess.run([exe] + args + ["--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # 0, or 3 for an answer the run could not support (status untrusted or incomplete): the
    # files are whole either way, and it is the same bytes that are compared.
    if p.returncode not in (0, 3) or not os.path.exists(os.path.join(out, "summary.json")):
        sys.stderr.write("compare_runs.py: %s %s exited with %d:\n%s" % (exe, " ".join(args), p.returncode, p.stderr))
        sys.exit(2)


def compare(name, old, new):
    lines = []
    old_files = {f for f in os.listdir(old) if f.endswith(".csv")}
    new_files = {f for f in os.listdir(new) if f.endswith(".csv")}
    for f in sorted(old_files - new_files):
        lines.append("only in old: %s" % f)
    for f in sorted(new_files - old_files):
        lines.append("only in new: %s" % f)
    for f in sorted(old_files & new_files):
        with open(os.path.join(old, f), "rb") as a, open(os.path.join(new, f), "rb") as b:
            if a.read() != b.read():
                lines.append("CSV differs: %s" % f)
    with open(os.path.join(old, "summary.json")) as a, open(os.path.join(new, "summary.json")) as b:
        so, sn = flatten(json.load(a)), flatten(json.load(b))
    for k in sorted(set(so) - set(sn)):
        lines.append("key only in old: %s = %r" % (k, so[k]))
    for k in sorted(set(sn) - set(so)):
        lines.append("key only in new: %s = %r" % (k, sn[k]))
    for k in sorted(set(so) & set(sn)):
        if k == "parameters.out":  # the two runs' own folders
            continue
        if so[k] != sn[k] and not (so[k] != so[k] and sn[k] != sn[k]):  # NaN == NaN here
            lines.append("value differs: %s: %r -> %r" % (k, so[k], sn[k]))
    print("== %s: %s" % (name, "same" if not lines else "%d differences" % len(lines)))
    for line in lines:
        print("   " + line)
    return len(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--work", help="folder for the runs' outputs (default: a new temporary folder)")
    parser.add_argument("--only", nargs="*", help="run only these run names")
    a = parser.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="compare_runs-")
    differences = 0
    for name, app, args in RUNS:
        if a.only and name not in a.only:
            continue
        old, new = os.path.join(work, "old", name), os.path.join(work, "new", name)
        run(a.old, app, args, old)
        run(a.new, app, args, new)
        differences += compare(name, old, new)
    print("same answers" if differences == 0 else "%d differences (outputs in %s)" % (differences, work))
    return 0 if differences == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
