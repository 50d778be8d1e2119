#!/usr/bin/env python3
"""Valid-input fuzzer: random option sets inside every app's documented ranges, each run briefly.

The ranges and choices come from each app's own --help ("(default D; [lo, hi])", "one of a, b"),
so the fuzzer follows the apps as they change. Each case changes a few options from their
defaults; the options that set the amount of work (sizes, durations, step counts, sweeps) are
drawn from a small part of their range (WORK below) so that a case takes a fraction of a second.

A case fails on any of:
  - a crash: killed by a signal, exit 1 (an unexpected failure), or any other code than
    0 (completed), 2 (refused), 3 (the run failed and said so);
  - a sanitizer report on stderr (the suite also runs under ASan + UBSan);
  - a refusal (exit 2) without an "error:" line, or with files written;
  - exit 0 or 3 without a whole summary.json, or a "completed" summary with an answer (a field
    schema.json marks as one) that is null or non-finite, unless its null means "it did not
    happen" (may_be_null);
  - a run that does not end within --timeout seconds.

Usage: valid_inputs.py BUILD_DIR WORK_DIR [--cases N] [--seed S] [--jobs J] [--timeout T]
Prints one line per failing case (the command to reproduce it) and a count by app and outcome;
exits 1 if any case failed.
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

APPS = ["ex1_random", "ex2_spring", "ex3_micro", "ex4_macro", "bonus1_slide3d", "bonus2_marble", "bonus3_gas"]

# Options never drawn: the run's plumbing, rendering (tests/render covers it) and the memory
# limit (the default, the memory available, is the one to exercise).
SKIP = {"help", "version", "scenario", "out", "frames", "fps", "playback-speed", "size", "supersample", "video",
        "radius-scale", "max-memory", "threads"}

# Work-setting options: (low, high, log-uniform) inside the documented range, per app ("*": all).
WORK = {
    "*": {"rows": (1, 10, False), "cols": (1, 12, False), "layers": (1, 4, False), "circles": (2, 120, False),
          "floor-depth": (1, 10, False), "t-end": (0.01, 4.0, True), "sample-every": (1, 50, True),
          "surfaces": (2, 3, False), "substeps": (0, 4, False), "steps": (2, 3000, True),
          "sweep-periods": (2, 4, False), "n": (3, 13, False), "particles": (1, 250, True),
          "max-blocks": (20, 40, False), "samples": (1, 40, False), "block-crossings": (0.1, 1.0, True),
          "sample-interval": (0.001, 0.5, True), "volume-factor": (1.1, 64.0, True)},
    "ex2_spring": {"t-end": (0.1, 5.0, True)},
    "bonus2_marble": {"t-end": (0.01, 0.3, True)},
    "bonus3_gas": {"wall-speed": (20.0, 3000.0, True), "pressure": (2e4, 1e7, True)},
}
# Work-setting options drawn in every case (the others keep their default in most cases).
ALWAYS = {"t-end", "steps", "n", "particles", "max-blocks", "block-crossings", "sweep-periods", "decay-dts", "part",
          "seeds"}
# Text options that take values outside a list (drawn from these).
TEXT = {
    "decay-dts": lambda r: ",".join(sorted({f"{r.choice([0.005, 0.01, 0.02, 0.05, 0.1, 0.3]):g}"
                                            for _ in range(r.randint(1, 3))})),
    "sweep-v0": lambda r: ",".join(sorted({f"{r.uniform(0.5, 9):.2f}" for _ in range(r.randint(2, 3))})),
    "sweep-speeds": lambda r: ",".join(sorted({f"{r.uniform(50, 3000):.1f}" for _ in range(r.randint(1, 2))})),
}
# Chance that an option is changed from its default in a case.
CHANGE = 0.25

OPTION = re.compile(r"^\s+--([a-z0-9-]+)(?:,--no-[a-z0-9-]+\{false\})?\s+(NUMBER\|auto|INTEGER\|auto|NUMBER|INTEGER|TEXT)?\s*(.*)$")


def bound(text):
    """A range end of --help: a number, inf, -inf or 2^64."""
    text = text.strip()
    return float(2 ** 64) if text == "2^64" else float(text)


def parse_help(text):
    """{name: spec} from an app's --help: kind flag/number/integer/choice/text, range, default."""
    specs = {}
    for line in text.splitlines():
        m = OPTION.match(line)
        if not m:
            continue
        name, kind, rest = m.group(1), m.group(2), m.group(3)
        if name in SKIP:
            continue
        spec = {"default": None}
        d = re.search(r"\(default ([^;)]*)(?:; (.*))?\)\s*$", rest)
        if d:
            spec["default"] = d.group(1)
        allowed = d.group(2) if d and d.group(2) else ""
        if kind is None:
            spec["kind"] = "flag"
        elif kind == "TEXT":
            choice = re.match(r"one of (.*)$", allowed)
            spec["kind"] = "choice" if choice else "text"
            if choice:
                spec["choices"] = [c.strip() for c in choice.group(1).split(",")]
        else:
            spec["kind"] = "integer" if kind.startswith("INTEGER") else "number"
            spec["auto"] = kind.endswith("|auto")
            r = re.match(r"([\[(])([^,]+), ([^\])]+)([\])])", allowed)
            if r:
                spec["range"] = (r.group(1), bound(r.group(2)), bound(r.group(3)), r.group(4))
        specs[name] = spec
    return specs


def draw_number(r, spec, work):
    lo_bracket, lo, hi, hi_bracket = spec.get("range", ("(", -math.inf, math.inf, ")"))
    if spec.get("auto") and r.random() < 0.2:
        return "auto"
    if work:
        a, b, log = work
        a, b = max(a, lo), min(b, hi)
        x = math.exp(r.uniform(math.log(a), math.log(b))) if log and a > 0 else r.uniform(a, b)
    else:
        try:
            centre = float(spec["default"])
        except (TypeError, ValueError):
            centre = 1.0
        if centre == 0.0:
            centre = 1.0 if hi > 0 else -1.0
        if r.random() < 0.1 and math.isfinite(lo) and math.isfinite(hi):
            x = r.choice([lo, hi])  # an end of the range
        else:
            x = abs(centre) * 10.0 ** r.uniform(-1.5, 1.5) * (1.0 if centre > 0 or r.random() < 0.5 else -1.0)
        x = min(max(x, lo), hi)
    if spec["kind"] == "integer":
        x = round(x)
        x = min(max(x, math.ceil(lo)), math.floor(hi))
    if x == lo and lo_bracket == "(":
        return None
    if x == hi and hi_bracket == ")":
        return None
    return str(int(x)) if spec["kind"] == "integer" else f"{x:.6g}"


def draw_case(r, app, specs):
    args = []
    work = dict(WORK["*"])
    work.update(WORK.get(app, {}))
    for name, spec in sorted(specs.items()):
        always = name in ALWAYS  # keeps every case brief
        if not always and r.random() >= CHANGE:
            continue
        if spec["kind"] == "flag":
            args.append(f"--{name}" if r.random() < 0.5 else f"--no-{name}")
        elif spec["kind"] == "choice":
            args += [f"--{name}", r.choice(spec["choices"])]
        elif spec["kind"] == "text":
            if name in TEXT:
                args += [f"--{name}", TEXT[name](r)]
        elif name == "seeds":  # floors of the slides' ensemble: a few (auto could run hundreds)
            args += ["--seeds", str(r.randint(1, 3))]
        else:
            value = draw_number(r, spec, work.get(name))
            if value is not None:
                args += [f"--{name}", value]
    if app in ("ex3_micro", "bonus1_slide3d") and "--sweep" in args and "--surfaces" not in args:
        args += ["--surfaces", "2"]
    return args


def missing_answers(fields, value, path="results"):
    """Paths of the answers (schema.json: "answer": true) that are null or non-finite in value,
    except those whose null means "it did not happen" (may_be_null)."""
    found = []
    for f in fields:
        v = value.get(f["name"]) if isinstance(value, dict) else None
        where = f"{path}.{f['name']}"
        if f["kind"] in ("group", "optional") and isinstance(v, dict):
            found += missing_answers(f["fields"], v, where)
        elif f["kind"] == "list" and isinstance(v, list):
            for i, item in enumerate(v):
                found += missing_answers(f["fields"], item, f"{where}[{i}]")
        elif f.get("answer") and not f.get("may_be_null") and f["kind"] in ("number", "integer"):
            if v is None or (isinstance(v, float) and not math.isfinite(v)):
                found.append(where)
    return found


def run_case(binary, args, out, timeout):
    """(outcome, detail): outcome 'ok:<status>', 'refused' or 'FAIL'."""
    shutil.rmtree(out, ignore_errors=True)
    command = [binary] + args + ["--out", out]
    try:
        p = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=timeout,
                           text=True, errors="replace")
    except subprocess.TimeoutExpired:
        return "FAIL", f"no end within {timeout} s"
    err = p.stderr
    if "runtime error:" in err or "Sanitizer" in err:
        return "FAIL", "sanitizer report: " + err.strip().splitlines()[0][:300]
    if p.returncode == 2:
        if "error:" not in err:
            return "FAIL", "exit 2 without an error line"
        if os.path.isdir(out) and os.listdir(out):
            return "FAIL", "exit 2 with files written: " + ", ".join(sorted(os.listdir(out)))
        return "refused", ""
    if p.returncode not in (0, 3):
        return "FAIL", f"exit {p.returncode}: " + (err.strip().splitlines() or [""])[-1][:300]
    try:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f, parse_constant=lambda c: float(c))
    except (OSError, ValueError) as e:
        return "FAIL", f"exit {p.returncode} without a whole summary.json ({e})"
    status = summary.get("status", "?")
    if p.returncode == 0 and status == "completed":
        try:
            with open(os.path.join(out, "schema.json")) as f:
                schema = json.load(f)
        except (OSError, ValueError) as e:
            return "FAIL", f"'completed' without a whole schema.json ({e})"
        bad = missing_answers(schema.get("results", []), summary.get("results", {}))
        if bad:
            return "FAIL", "'completed' with answers that have no value: " + ", ".join(bad[:5])
    if p.returncode == 0 and status in ("failed", "energy drift", "incomplete", "untrusted"):
        return "FAIL", f"exit 0 with status '{status}'"
    return f"ok:{status}", ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("work")
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--apps", default=",".join(APPS))
    o = ap.parse_args()
    apps = o.apps.split(",")
    binaries = {a: os.path.join(o.build, a) for a in apps}
    specs = {}
    for a, b in binaries.items():
        specs[a] = parse_help(subprocess.run([b, "--help"], capture_output=True, text=True, check=True).stdout)
        if len(specs[a]) < 5:
            sys.exit(f"valid_inputs: could not read the options of {a} from its --help")
    cases = []
    for k in range(o.cases):
        a = apps[k % len(apps)]
        # One generator per case, seeded by (seed, app, case): a new option of one app changes
        # that app's cases only, and a case can be drawn again on its own.
        cases.append((k, a, draw_case(random.Random(f"{o.seed}:{a}:{k}"), a, specs[a])))
    os.makedirs(o.work, exist_ok=True)

    def one(case):
        k, a, args = case
        out = os.path.join(o.work, f"case{k % (4 * o.jobs)}_{k}")
        start = time.monotonic()
        outcome, detail = run_case(binaries[a], args, out, o.timeout)
        shutil.rmtree(out, ignore_errors=True)
        return k, a, args, outcome, detail, time.monotonic() - start

    counts, failures, seconds, slowest = {}, [], {}, []
    with concurrent.futures.ThreadPoolExecutor(max_workers=o.jobs) as pool:
        for k, a, args, outcome, detail, took in pool.map(one, cases):
            seconds[a] = seconds.get(a, 0.0) + took
            slowest = sorted(slowest + [(took, k, a, args)], reverse=True)[:5]
            counts.setdefault(a, {}).setdefault(outcome, 0)
            counts[a][outcome] += 1
            if outcome == "FAIL":
                failures.append(f"FAIL case {k}: {a} {' '.join(args)}\n    {detail}")
    for f in failures:
        print(f)
    for a in apps:
        print(f"{a}: " + ", ".join(f"{n} {kind}" for kind, n in sorted(counts.get(a, {}).items())) +
              f" ({seconds.get(a, 0.0):.1f} s)")
    for took, k, a, args in slowest:
        print(f"slowest: case {k} ({took:.1f} s): {a} {' '.join(args)}")
    print(f"{o.cases} cases (seed {o.seed}), {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
