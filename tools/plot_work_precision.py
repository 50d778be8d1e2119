#!/usr/bin/python3
"""Draws the work-precision diagram and the energy-drift plot from work_precision's CSV.

Usage: tools/plot_work_precision.py RESULTS.csv [OUT_DIR]
Writes OUT_DIR/work_precision.png (error against CPU time, log-log, one panel per problem, one
line per method; springs solid with filled markers, Boost.Odeint dashed with open markers) and
OUT_DIR/energy_drift.png (largest relative energy error against the time step dt, with each
method's CPU time per step in its legend entry).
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
    if library == "springs":
        return dict(linestyle="-", marker=marker, markersize=5)
    return dict(linestyle="--", marker=marker, markersize=5, markerfacecolor="none")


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


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[2] if len(sys.argv) > 2 else "."
    os.makedirs(out, exist_ok=True)
    rows = read(sys.argv[1])
    plot_accuracy(rows, out)
    plot_drift(rows, out)


if __name__ == "__main__":
    main()
