#!/usr/bin/python3
"""Writes docs/answers.md, the exercise's answers at a glance, from real runs' summary.json.

Usage: tools/answers.py BUILD_DIR [--docs FILE] [--check] [--only EXERCISE]

Every row of ROWS below is one answer: the command that produces it (an app of BUILD_DIR with
its options, run into a scratch folder), where its value, standard error and 95 % interval sit
in that run's summary.json, and its reference value (a number with its source, or another
field of the same summary). Each command runs once, whatever the number of rows it feeds. The
numbers in the document are the runs' own, rounded to the error's two significant digits (six
significant digits without an error); none is typed.

--check   write nothing; exit 1 if the document differs from what the runs give now, printing
          the difference (a ctest runs this: the document cannot go stale, and an edited number
          fails it). Every row's command is fast (seconds), so every row is checked.
--only X  only exercise X's table (ex1, ex2, ..., bonus3); the others keep their lines.

Exit codes: 0 written (or current); 1 stale (--check); 2 bad arguments or a run that failed.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import doc_section

BEGIN, END = "<!-- answers: begin -->", "<!-- answers: end -->"

EXERCISES = [
    ("ex1", "Exercise 1: three particles under a random force", "exercises/ex1.md"),
    ("ex2", "Exercise 2: two particles and a spring", "exercises/ex2.md"),
    ("ex3", "Exercise 3: the microscopic object sliding on 16 circles", "exercises/ex3.md"),
    ("ex4", "Exercise 4: the macroscopic object", "exercises/ex4.md"),
    ("bonus1", "Bonus 1: the object in 3D", "exercises/bonus1.md"),
    ("bonus2", "Bonus 2: a marble dropped into an elastic net", "exercises/bonus2.md"),
    ("bonus3", "Bonus 3: a hard-sphere gas in a box", "exercises/bonus3.md"),
]

# (exercise, answer, command, value path, error path or None, interval path or None,
#  reference: None, (number, source) or ("field", path, source))
# A path is a dotted path into summary.json's results; [k] indexes a list.
ROWS = [
    ("ex1", "velocity variance per component, second half", ["ex1_random"], "velocity_variance_second_half",
     "velocity_variance_second_half_error", None, ("field", "velocity_variance_stationary", "stationary discrete Ornstein-Uhlenbeck")),
    ("ex2", "(a) period", ["ex2_spring"], "a.period_numeric", "a.period_numeric_error", None,
     ("field", "a.period_analytic", "2 pi / sqrt(2 ks/m)")),
    ("ex2", "(b) energy variation per oscillation, leap-frog dt = 0.001", ["ex2_spring"],
     "b.energy_variation_per_oscillation", None, None, (20.0 * 1e-3 ** 2 / 4, "(omega dt)^2/4, leap-frog's leading order")),
    ("ex2", "(b) largest leap-frog dt with < 1 % energy variation", ["ex2_spring"],
     "b.largest_dt_under_tolerance.leapfrog.largest_dt", None, None,
     (0.2 / math.sqrt(20.0), "0.2/omega, where (omega dt)^2/4 = 1 %")),
    ("ex2", "(b) leap-frog stability limit", ["ex2_spring"], "b.leapfrog_stability_limit_dt", None, None,
     (0.447214, "2/omega")),
    ("ex2", "(c) time to decay to 10 %, dt = 0.001", ["ex2_spring"], "c.by_dt[0].decay_time_numeric",
     "c.by_dt[0].decay_time_numeric_error", None,
     ("field", "c.decay_time_analytic", "ln(10) m / kd")),
    ("ex2", "(d) angular momentum, relative variation", ["ex2_spring"], "d.angular_momentum_relative_variation",
     None, None, (0.0, "conserved")),
    ("ex2", "(d) equilibrium length of the rotating spring", ["ex2_spring"], "d.equilibrium_length_numeric",
     "d.equilibrium_length_numeric_error", None, ("field", "d.equilibrium_length_analytic", "J^2/(mu l^3) = ks (l - L)")),
    ("ex3", "mu, v0 = 3", ["ex3_micro", "--v0", "3"], "floors.mu", "floors.mu_error", "floors.mu_ci95", None),
    ("ex3", "mu, v0 = 5", ["ex3_micro", "--v0", "5"], "floors.mu", "floors.mu_error", "floors.mu_ci95", None),
    ("ex3", "mu, v0 = 7", ["ex3_micro", "--v0", "7"], "floors.mu", "floors.mu_error", "floors.mu_ci95", None),
    ("ex3", "dmu/dv0 over v0 = 3, 5, 7, 100 floors each", ["ex3_micro", "--sweep"],
     "velocity_dependence.slope_dmu_dv0", None, "velocity_dependence.ci95", (0.0, "no velocity dependence")),
    ("ex4", "(a) mu, damped object (kd = 5), v0 = 5", ["ex4_macro"], "a_floors.mu", "a_floors.mu_error", "a_floors.mu_ci95", None),
    ("ex4", "(b) mu, stiff object (ks = 1000, kd = 50), v0 = 10", ["ex4_macro"], "b_floors.mu", "b_floors.mu_error",
     "b_floors.mu_ci95", None),
    ("ex4", "(a) dmu/dv0 over v0 = 3, 5, 7, 100 floors each", ["ex4_macro", "--sweep"],
     "a.velocity_dependence.slope_dmu_dv0", None, "a.velocity_dependence.ci95", (0.0, "no velocity dependence")),
    ("ex4", "(b) dmu/dv0 over v0 = 5, 10, 15, 100 floors each", ["ex4_macro", "--sweep"],
     "b.velocity_dependence.slope_dmu_dv0", None, "b.velocity_dependence.ci95", (0.0, "no velocity dependence")),
    ("bonus1", "mu, 3D object on spheres", ["bonus1_slide3d"], "floors.mu", "floors.mu_error", "floors.mu_ci95",
     None),
    ("bonus2", "largest sag", ["bonus2_marble"], "largest_sag", "largest_sag_error", None, None),
    ("bonus2", "bounces", ["bonus2_marble"], "bounce_count", None, None, None),
    ("bonus2", "final sag", ["bonus2_marble"], "final_sag", "final_sag_error", None,
     ("field", "static.sag", "static equilibrium, solved directly")),
    ("bonus3", "(a) P V / (N k T), 8 gases", ["bonus3_gas", "--seeds", "8"], "gases.ratio_wall_to_ideal.mean",
     "gases.ratio_wall_to_ideal.mean_error", "gases.ratio_wall_to_ideal.ci95", (1.0, "ideal gas, Eq. 35")),
    ("bonus3", "(a) P_wall / closed-box hard-sphere law, 8 gases", ["bonus3_gas", "--seeds", "8"],
     "gases.ratio_wall_to_finite_box.mean", "gases.ratio_wall_to_finite_box.mean_error",
     "gases.ratio_wall_to_finite_box.ci95", (1.0, "the law holds")),
    ("bonus3", "(b) T_final / T_0, u = 1 m/s, 8 gases", ["bonus3_gas", "--seeds", "8"],
     "gases.temperature_ratio.mean", "gases.temperature_ratio.mean_error", "gases.temperature_ratio.ci95",
     ("field", "gases.ratio_adiabat_closed_box", "adiabat of hard spheres in this box")),
]


def fail(message):
    """Stops with exit 2 (a bad argument or a run that failed; 1 means a stale document)."""
    sys.stderr.write("answers.py: %s\n" % message)
    sys.exit(2)


def lookup(results, path):
    value = results
    for part in path.replace("]", "").replace("[", ".").split("."):
        value = value[int(part)] if isinstance(value, list) else value[part]
    return value


def significant(x, digits):
    """x to `digits` significant digits, without an exponent where it reads as well."""
    if x == 0:
        return "0"
    return "%.*g" % (digits, x)


def rounded(value, error):
    """value and error, the value to the error's two significant digits."""
    if error is None or not error > 0:
        return significant(value, 6), ""
    decimals = max(0, 1 - int(math.floor(math.log10(error))))
    if decimals > 0 and abs(value) < 1e6:
        return "%.*f" % (decimals, value), "%.*f" % (decimals, error)
    return significant(value, 6), significant(error, 2)


def command_text(cmd):
    return "`" + " ".join(["./" + cmd[0]] + cmd[1:]) + "`"


def run(build, cmd, scratch):
    out = os.path.join(scratch, "_".join(cmd).replace("-", "").replace(",", "_"))
    proc = subprocess.run([os.path.join(os.path.abspath(build), cmd[0])] + cmd[1:] + ["--out", out], cwd=build,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    except OSError:
        fail("%s wrote no summary (exit %d): %s" % (" ".join(cmd), proc.returncode, proc.stderr))
    if summary.get("status") not in ("completed", "stopped"):
        fail("%s ended with status %s (exit %d): %s"
             % (" ".join(cmd), summary.get("status"), proc.returncode, proc.stderr.strip()))
    return summary


def row_line(row, summary):
    _, answer, cmd, value_path, error_path, interval_path, reference = row
    results = summary["results"]
    value = lookup(results, value_path)
    error = lookup(results, error_path) if error_path else None
    shown, shown_error = rounded(value, error)
    cell = shown + (" +- " + shown_error if shown_error else "")
    interval = ""
    if interval_path:
        low, high = lookup(results, interval_path)
        decimals = len(shown.split(".")[1]) if "." in shown else 0
        interval = "%.*f to %.*f" % (decimals, low, decimals, high)
    ref, diff = "", ""
    if reference is not None:
        if reference[0] == "field":
            ref_value, source = lookup(results, reference[1]), reference[2]
        else:
            ref_value, source = reference
        ref = significant(ref_value, 6) + " (" + source + ")"
        difference = value - ref_value
        if error:
            diff = "%.1f errors" % (difference / error)
        else:
            diff = significant(difference, 2) if difference else "0"
    seed = summary["parameters"].get("seed")
    return "| %s | %s | %s | %s | %s | %s%s |" % (answer, cell, interval or "-", ref or "-", diff or "-",
                                                command_text(cmd), "" if seed is None else ", seed %s" % seed)


def document(rows_by_exercise):
    lines = [BEGIN]
    for key, title, page in EXERCISES:
        lines += ["", "## %s" % title, "", "Details, figures and what the options change: [%s](%s)." % (page, page), "",
                  "| answer | value +- error | 95 % interval | reference | difference | command |",
                  "|---|---|---|---|---|---|"]
        lines += rows_by_exercise[key]
    lines += ["", END]
    return lines


def existing_rows(text):
    """The row lines of the document, by exercise and answer."""
    rows, current = {}, None
    for line in text.splitlines():
        if line.startswith("## "):
            current = next((k for k, t, _ in EXERCISES if t == line[3:]), None)
        elif current and line.startswith("| ") and not line.startswith("| answer |"):
            rows[(current, line.split(" | ")[0][2:])] = line
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("--docs", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "answers.md"))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--only", choices=[k for k, _, _ in EXERCISES])
    a = ap.parse_args()
    with open(a.docs) as f:
        text = f.read()
    head, _, tail = doc_section.split(text, BEGIN, END, a.docs, "answers.py")
    old = existing_rows(text)
    summaries, rows = {}, {k: [] for k, _, _ in EXERCISES}
    with tempfile.TemporaryDirectory() as scratch:
        for row in ROWS:
            key, answer, cmd = row[0], row[1], row[2]
            if a.only and key != a.only:
                if (key, answer) not in old:
                    fail("the document has no row '%s' of %s to keep; write it without --only" % (answer, key))
                rows[key].append(old[(key, answer)])
                continue
            if tuple(cmd) not in summaries:
                summaries[tuple(cmd)] = run(a.build, cmd, scratch)
            rows[key].append(row_line(row, summaries[tuple(cmd)]))
    return doc_section.write_or_check(a.docs, text, head + "\n".join(document(rows)) + tail, a.check, "answers.py", a.build)


if __name__ == "__main__":
    sys.exit(main())
