#!/usr/bin/python3
"""Draws the work-precision diagram and the energy-drift plot from work_precision's CSV.

Usage: tools/plot_work_precision.py RESULTS.csv [OUT_DIR]
Writes OUT_DIR/work_precision.png (error against CPU time, log-log, one panel per problem, one
line per method; springs solid with filled markers, Boost.Odeint dashed with open markers) and
OUT_DIR/energy_drift.png (largest relative energy error against the time step dt, with each
method's CPU time per step in its legend entry), and prints the README's table: the CPU time each
method needs to reach an error of 1e-4 and 1e-8 on each problem (log-log interpolation between
the two runs around that error) and the best springs method against the best Odeint stepper.
"""
import csv
import math
import os
import statistics
import sys
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = "osD^vP*Xh<>"


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def style(library, index):
    marker = MARKERS[index % len(MARKERS)]
    color = plt.get_cmap("tab20")(index % 20)
    if library == "springs":
        return dict(linestyle="-", marker=marker, markersize=5, color=color)
    return dict(linestyle="--", marker=marker, markersize=5, markerfacecolor="none", color=color)


def finite_positive(*values):
    return all(math.isfinite(v) and v > 0 for v in values)


def plot_accuracy(rows, out):
    problems = sorted({r["problem"] for r in rows if r["study"] == "accuracy"},
                      key=["oscillator", "rotating", "lattice"].index)
    fig, axes = plt.subplots(1, len(problems), figsize=(5.2 * len(problems), 4.6), squeeze=False)
    methods = sorted({(r["library"], r["method"]) for r in rows}, key=lambda m: (m[0] != "springs", m[1]))
    for ax, problem in zip(axes[0], problems):
        for i, (library, method) in enumerate(methods):
            pts = [(float(r["cpu_seconds"]), float(r["error"])) for r in rows
                   if r["study"] == "accuracy" and r["problem"] == problem and r["method"] == method
                   and r["library"] == library]
            pts = sorted(p for p in pts if finite_positive(*p) and p[1] < 10.0)
            if pts:
                ax.loglog(*zip(*pts), label=f"{method} ({library})", **style(library, i))
        ax.set_title(problem)
        ax.set_xlabel("CPU time per run [s]")
        ax.set_ylabel("error at T [length]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("Work-precision: error against CPU time (springs solid, Boost.Odeint dashed)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "work_precision.png"), dpi=110)


def plot_drift(rows, out):
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    drift = [r for r in rows if r["study"] == "drift"]
    methods = sorted({(r["library"], r["method"]) for r in drift}, key=lambda m: (m[0] != "springs", m[1]))
    for i, (library, method) in enumerate(methods):
        mine = [r for r in drift if r["method"] == method and r["library"] == library]
        pts = sorted((float(r["dt"]), float(r["energy_error"])) for r in mine)
        pts = [p for p in pts if finite_positive(*p) and p[1] < 1.0]
        if pts:
            ns = statistics.median(float(r["ns_per_step"]) for r in mine)
            ax.loglog(*zip(*pts), label=f"{method} ({library}), {ns:.0f} ns/step", **style(library, i))
    ax.set_xlabel("time step dt [time]")
    ax.set_ylabel("max |E - E0| / E0 over the run")
    ax.set_title("Energy drift, undamped 8 x 4 lattice, T = 1000")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy_drift.png"), dpi=110)


def time_to_reach(points, level):
    """Least CPU time at which a method's error reaches `level`: its cheapest run with error <= level,
    or the log-log interpolation between a run above and a cheaper-or-dearer run below it."""
    best = math.inf
    pts = sorted(points)
    for cpu, err in pts:
        if err <= level:
            best = min(best, cpu)
    for (c1, e1), (c2, e2) in zip(pts, pts[1:]):
        if (e1 - level) * (e2 - level) < 0 and e1 > 0 and e2 > 0:
            f = (math.log(level) - math.log(e1)) / (math.log(e2) - math.log(e1))
            best = min(best, math.exp(math.log(c1) + f * (math.log(c2) - math.log(c1))))
    return best


def fmt(seconds):
    if not math.isfinite(seconds):
        return "-"
    return f"{seconds * 1e6:.0f} us" if seconds < 1e-3 else f"{seconds * 1e3:.2f} ms"


def print_table(rows):
    acc = [r for r in rows if r["study"] == "accuracy"]
    methods = sorted({(r["library"], r["method"]) for r in acc}, key=lambda m: (m[0] != "springs", m[1]))
    table = {}
    for problem in ["oscillator", "rotating", "lattice"]:
        for level in (1e-4, 1e-8):
            times = {}
            for lib, m in methods:
                pts = [(float(r["cpu_seconds"]), float(r["error"])) for r in acc
                       if r["problem"] == problem and r["method"] == m and r["library"] == lib]
                pts = [p for p in pts if finite_positive(*p)]
                times[(lib, m)] = time_to_reach(pts, level) if pts else math.inf
            table[(problem, level)] = times
    # Columns: the methods within 3x of the fastest at some level.
    methods = [k for k in methods if any(t[k] <= 3 * min(t.values()) for t in table.values())]
    print("| problem | error | " + " | ".join(f"{m} ({lib})" for lib, m in methods)
          + " | best springs | best Odeint | Odeint / springs |")
    print("|---|---|" + "---|" * (len(methods) + 3))
    for (problem, level), times in table.items():
        best = {lib: min(((t, m) for (l, m), t in times.items() if l == lib), default=(math.inf, "-"))
                for lib in ("springs", "odeint")}
        ratio = best["odeint"][0] / best["springs"][0] if math.isfinite(best["springs"][0]) else math.nan
        print(f"| {problem} | {level:.0e} | " + " | ".join(fmt(times[k]) for k in methods)
              + f" | {best['springs'][1]} {fmt(best['springs'][0])} | {best['odeint'][1]} {fmt(best['odeint'][0])}"
              + f" | {ratio:.2f} |")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[2] if len(sys.argv) > 2 else "."
    os.makedirs(out, exist_ok=True)
    rows = read(sys.argv[1])
    plot_accuracy(rows, out)
    plot_drift(rows, out)
    print_table(rows)


if __name__ == "__main__":
    main()
