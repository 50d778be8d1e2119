#!/usr/bin/python3
"""Draws the exercise report's figures from an app's output folder.

Usage: tools/plot.py OUT_DIR [--to FIG_DIR] [--format png|pdf]

OUT_DIR is a folder written by ex1_random, ex2_spring, ex3_micro, ex4_macro, bonus1_slide3d,
bonus2_marble or bonus3_gas; the app is taken from summary.json's "app" key and the parts drawn
are the ones its "results" hold. The columns of every CSV file, with their units and meanings,
come from the run's schema.json (the CSV header must agree with it); columns are found by name,
never by position, the energy plots take every column whose unit is an energy, and every axis
carries the unit (and, for a quantity without a symbol here, the meaning) the schema gives.
A folder without schema.json (an older run) is read from its CSV headers alone. Figures go to
FIG_DIR (default OUT_DIR/plots).

Exit codes: 0 figures written; 1 the folder is not an app's output (no summary.json, unknown
app, a CSV missing or without a needed column); 2 bad arguments.
"""

import argparse
import json
import math
import os
import re
import sys

try:
    import matplotlib
    matplotlib.use("Agg")  # files only, never a window
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as error:  # pragma: no cover - depends on the interpreter
    sys.stderr.write("plot.py: needs matplotlib and numpy (%s); Debian: apt-get install "
                     "python3-matplotlib python3-numpy, and run it with /usr/bin/python3\n" % error)
    sys.exit(1)


class PlotError(Exception):
    """An output folder that cannot be drawn; reported on stderr with exit code 1."""


# ---- reading --------------------------------------------------------------------------------------

HEADER_CELL = re.compile(r"^\s*(.*?)\s*\[(.*)\]\s*$")


class Table:
    """One CSV file: its columns by name, each with its unit and meaning from the run's schema
    (or, without a schema, the unit from the header)."""

    def __init__(self, path, schema_columns=None):
        self.path = path
        self.name = os.path.basename(path)
        with open(path, "r", encoding="utf-8") as f:
            header = f.readline().strip()
        if not header:
            raise PlotError("%s is empty" % path)
        self.names, self.units, self.descriptions = [], {}, {}
        for cell in header.split(","):
            m = HEADER_CELL.match(cell)
            name, unit = (m.group(1), m.group(2)) if m else (cell.strip(), "")
            self.names.append(name)
            self.units[name] = unit
        if schema_columns is not None:
            described = [c["name"] for c in schema_columns]
            if described != self.names:
                raise PlotError("%s: the header's columns %s are not the schema's %s" % (path, self.names, described))
            for c in schema_columns:
                self.units[c["name"]] = c.get("unit", "")
                self.descriptions[c["name"]] = c.get("description", "")
        data = np.genfromtxt(path, delimiter=",", skip_header=1, dtype=float)
        data = np.atleast_2d(data) if data.size else np.empty((0, len(self.names)))
        if data.shape[1] != len(self.names):
            raise PlotError("%s: %d columns in the header but %d in the rows"
                            % (path, len(self.names), data.shape[1]))
        if data.shape[0] == 0:
            raise PlotError("%s has a header but no rows" % path)
        self.columns = {n: data[:, i] for i, n in enumerate(self.names)}

    def has(self, name):
        return name in self.columns

    def __getitem__(self, name):
        if name not in self.columns:
            raise PlotError("%s has no column '%s' (it has: %s)" % (self.path, name, ", ".join(self.names)))
        return self.columns[name]

    def unit(self, name):
        self[name]
        return self.units[name]

    def with_unit(self, units):
        """The columns whose unit is one of `units`, in the file's order."""
        return [n for n in self.names if self.units[n] in units]


# ---- labels and style -----------------------------------------------------------------------------

# How a column name is written on an axis or in a legend; unknown names are shown as they are.
SYMBOLS = {
    "t": "time $t$",
    "E_k": "$E_\\mathrm{k}$", "E_p": "$E_\\mathrm{p}$", "E_spring": "$E_\\mathrm{spring}$",
    "E_tot": "$E_\\mathrm{tot}$", "E_internal": "$E_\\mathrm{internal}$ (part of $E_\\mathrm{k}$)",
    "x_cm": "$x_\\mathrm{cm}$", "y_cm": "$y_\\mathrm{cm}$",
    "vx_cm": "centre-of-mass velocity $v_{x,\\mathrm{cm}}$", "vy_cm": "$v_{y,\\mathrm{cm}}$",
    "spring_length": "spring length $|\\mathbf{x}_1-\\mathbf{x}_2|$",
    "angular_velocity": "angular velocity $\\omega$",
    "angular_momentum": "angular momentum $\\mathfrak{L}$",
    "angular_momentum_half_step": "$\\mathfrak{L}$ from half-step velocities",
    "dt": "time step $\\Delta t$",
    "energy_variation_per_oscillation": "relative energy variation per oscillation",
    "decay_time_numeric": "decay time to 10 % amplitude",
}

COLOURS = {"E_k": "tab:blue", "E_p": "tab:green", "E_spring": "tab:orange", "E_tot": "black",
           "E_internal": "tab:red"}


def nice_unit(unit):
    """'mass length^2/time' -> 'mass length$^2$/time'; '1' (dimensionless) stays '1'."""
    return re.sub(r"\^(-?\d+)", r"$^{\1}$", unit)


def symbol(name, table=None):
    """A column's symbol; a column without one is named by its meaning from the schema."""
    m = re.match(r"^([xy])(\d+)$", name)
    if m:
        return "$%s_%s$" % m.groups()
    if name in SYMBOLS:
        return SYMBOLS[name]
    if table is not None and table.descriptions.get(name):
        return table.descriptions[name]
    return name.replace("_", " ")


def axis_label(table, name, text=None):
    return "%s [%s]" % (text or symbol(name, table), nice_unit(table.unit(name)))


def style():
    plt.rcParams.update({
        "figure.figsize": (7.0, 4.3), "figure.dpi": 100, "savefig.dpi": 120,
        "axes.grid": True, "grid.alpha": 0.3, "axes.titlesize": 11, "axes.labelsize": 10,
        "legend.fontsize": 9, "legend.framealpha": 0.9, "lines.linewidth": 1.5,
        "axes.formatter.useoffset": False, "axes.formatter.limits": (-4, 5),
    })


def fmt(value, digits=4):
    return "%.*g" % (digits, value)


def reading(value, scale):
    """A value at t = 0 for a legend; rounding noise (1e-28 next to 800) reads as 0."""
    return "0" if abs(value) <= 1e-12 * scale else fmt(value)


def start_at_zero(ax, t):
    """Time axes begin at t = 0 so that the readings there are the initial conditions."""
    ax.set_xlim(0.0, float(np.max(t)) if np.max(t) > 0 else 1.0)


def keep_flat_lines_flat(ax, values):
    """A quantity constant to rounding would otherwise fill the axis with its 1e-15 wiggles."""
    lo, hi = float(np.min(values)), float(np.max(values))
    scale = max(abs(lo), abs(hi), 1e-300)
    if hi - lo < 1e-3 * scale:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - 0.05 * scale, mid + 0.05 * scale)


class Figures:
    """Where figures go, and the list of what was written."""

    def __init__(self, out_dir, fig_dir, fmt_):
        self.out_dir, self.fig_dir, self.format = out_dir, fig_dir, fmt_
        self.written = []

    def save(self, fig, stem):
        os.makedirs(self.fig_dir, exist_ok=True)
        path = os.path.join(self.fig_dir, "%s.%s" % (stem, self.format))
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
        self.written.append(path)


# ---- figure kinds ---------------------------------------------------------------------------------

def plot_energies(figs, table, stem, title):
    """Every energy column of the file (E_k, E_p, E_spring, E_tot; E_internal, a part of E_k,
    dashed) against time."""
    t = table["t"]
    fig, ax = plt.subplots()
    energies = table.with_unit(("energy (normalised)", "J"))
    names = [n for n in energies if n != "E_internal"]
    if not names:
        raise PlotError("%s has no energy column" % table.path)
    scale = max(float(np.max(np.abs(table[n]))) for n in names)
    for n in energies:
        ax.plot(t, table[n], color=COLOURS.get(n), ls="--" if n == "E_internal" else "-",
                label="%s  (t = 0: %s)" % (symbol(n, table), reading(table[n][0], scale)))
    ax.set_xlabel(axis_label(table, "t"))
    ax.set_ylabel(axis_label(table, names[0], "energy"))
    start_at_zero(ax, t)
    # Headroom above the highest curve (usually E_tot) for the legend.
    shown = np.concatenate([table[n] for n in names])
    lo, hi = float(np.min(shown)), float(np.max(shown))
    span = hi - lo if hi > lo else max(abs(hi), 1.0)
    ax.set_ylim(lo - 0.05 * span, hi + 0.4 * span)
    ax.set_title(title)
    ax.legend(loc="upper right", ncol=2, fontsize=8)
    figs.save(fig, stem)


def plot_friction(figs, table, friction, stem, title, g=None, floors=None):
    """vx_cm against time with the fitted straight line over the fit interval; mu in the legend
    (this floor's, and over the floors when more ran)."""
    t, vx = table["t"], table["vx_cm"]
    fig, ax = plt.subplots()
    ax.plot(t, vx, color="tab:blue", label="%s  (t = 0: %s)" % (symbol("vx_cm"), fmt(vx[0])))
    t0, t1 = friction.get("t_begin"), friction.get("t_end")
    if t0 is not None and t1 is not None and t1 > t0:
        tt = np.array([t0, t1])
        label = "fit $v = %s %s %s\\,t$ over t = %s to %s: $-a/g$ = %s" % (
            fmt(friction["intercept"]), "-" if friction["slope"] < 0 else "+", fmt(abs(friction["slope"])),
            fmt(t0, 3), fmt(t1, 3), fmt(friction.get("mu_deceleration", float("nan")), 3))
        if g is not None:
            label += " (g = %s)" % fmt(g)
        label += "\nthis floor: $\\mu$ = %s" % fmt(friction["mu"], 3)
        if friction.get("error_dof", 0) > 0:
            label += " $\\pm$ %s" % fmt(friction.get("mu_error", float("nan")), 2)
        if floors and floors.get("mu") is not None:
            label += "\n%s floors: $\\mu$ = %s $\\pm$ %s" % (
                floors.get("floors", "?"), fmt(floors["mu"], 3), fmt(floors.get("mu_error", float("nan")), 2))
            judged = floors
        else:
            judged = friction
        if not judged.get("trusted", True):
            label += "\nnot trusted: %s" % judged.get("verdict", "")
        ax.plot(tt, friction["intercept"] + friction["slope"] * tt, color="tab:red", ls="--", lw=2, label=label)
        ax.axvspan(t0, t1, color="tab:red", alpha=0.06, lw=0)
    ax.set_xlabel(axis_label(table, "t"))
    ax.set_ylabel(axis_label(table, "vx_cm"))
    start_at_zero(ax, t)
    # Headroom above the curve for the legend, which would otherwise sit on the data.
    lo, hi = float(np.min(vx)), float(np.max(vx))
    span = hi - lo if hi > lo else max(abs(hi), 1.0) * 0.1
    ax.set_ylim(lo - 0.05 * span, hi + 0.9 * span)
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8)
    figs.save(fig, stem)


def particle_indices(table):
    return sorted({int(m.group(1)) for n in table.names for m in [re.match(r"^x(\d+)$", n)]
                   if m and table.has("y%s" % m.group(1))})


def plot_paths(figs, table, stem, title, closed=True):
    """The particles' paths in the plane, with the start (and the triangle at t = 0) marked."""
    ids = particle_indices(table)
    if not ids:
        raise PlotError("%s has no x1,y1,... columns" % table.path)
    fig, ax = plt.subplots(figsize=(6.2, 6.0))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, i in enumerate(ids):
        x, y = table["x%d" % i], table["y%d" % i]
        c = colours[k % len(colours)]
        ax.plot(x, y, color=c, lw=1.0, label="particle %d, starts at (%s, %s)" % (i, fmt(x[0], 3), fmt(y[0], 3)))
        ax.plot(x[0], y[0], "o", color=c, ms=7)
        ax.plot(x[-1], y[-1], "s", color=c, ms=6, mfc="white")
    if closed and len(ids) > 2:
        xs = [table["x%d" % i][0] for i in ids] + [table["x%d" % ids[0]][0]]
        ys = [table["y%d" % i][0] for i in ids] + [table["y%d" % ids[0]][0]]
        ax.plot(xs, ys, color="grey", lw=0.8, ls=":", label="lines between the particles at t = 0")
    ax.plot([], [], "ko", ms=6, label="start (t = 0)")
    ax.plot([], [], "ks", ms=6, mfc="white", label="end (t = %s)" % fmt(table["t"][-1]))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [%s]" % nice_unit(table.unit("x%d" % ids[0])))
    ax.set_ylabel("y [%s]" % nice_unit(table.unit("y%d" % ids[0])))
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    figs.save(fig, stem)


def plot_positions_vs_time(figs, table, stem, title):
    """Motion along a line: every coordinate that changes against time, plus the spring length."""
    t = table["t"]
    fig, ax = plt.subplots()
    still = []
    for i in particle_indices(table):
        for axis in ("x", "y"):
            n = "%s%d" % (axis, i)
            v = table[n]
            if np.ptp(v) > 1e-12 * max(1.0, np.max(np.abs(v))):
                ax.plot(t, v, label="%s  (t = 0: %s)" % (symbol(n), fmt(v[0])))
            else:
                still.append("%s = %s" % (symbol(n), fmt(v[0])))
    if table.has("spring_length"):
        ax.plot(t, table["spring_length"], color="black", ls="--", lw=1.2,
                label="%s  (t = 0: %s)" % (symbol("spring_length"), fmt(table["spring_length"][0])))
    if still:
        ax.plot([], [], " ", label="constant: " + ", ".join(still))
    ax.set_xlabel(axis_label(table, "t"))
    ax.set_ylabel("position, length [%s]" % nice_unit(table.unit("x%d" % particle_indices(table)[0])))
    start_at_zero(ax, t)
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    figs.save(fig, stem)


# ---- apps -----------------------------------------------------------------------------------------

def need(out_dir, names):
    """The tables named, read only after checking that every one of them exists, each with its
    columns from the run's schema.json when there is one."""
    missing = [n for n in names if not os.path.isfile(os.path.join(out_dir, n))]
    if missing:
        raise PlotError("%s: missing %s" % (out_dir, ", ".join(missing)))
    schema_path = os.path.join(out_dir, "schema.json")
    columns = {}
    if os.path.isfile(schema_path):
        with open(schema_path, "r", encoding="utf-8") as f:
            columns = {entry["file"]: entry["columns"] for entry in json.load(f).get("files", [])}
        undescribed = [n for n in names if n not in columns]
        if undescribed:
            raise PlotError("%s: schema.json does not describe %s" % (out_dir, ", ".join(undescribed)))
    return {n: Table(os.path.join(out_dir, n), columns.get(n)) for n in names}


def draw_ex1(figs, summary):
    csv = "ex1_positions.csv"
    table = need(figs.out_dir, [csv])[csv]
    p = summary.get("parameters", {})
    plot_paths(figs, table, "ex1_paths",
               "Exercise 1: random walk of %d particles (dt = %s, %d steps)"
               % (len(particle_indices(table)), fmt(p.get("dt", float("nan"))), len(table["t"]) - 1))
    if table.has("E_k"):
        fig, ax = plt.subplots()
        ax.plot(table["t"], table["E_k"], color=COLOURS["E_k"],
                label="%s  (t = 0: %s)" % (symbol("E_k"), fmt(table["E_k"][0])))
        ax.set_xlabel(axis_label(table, "t"))
        ax.set_ylabel(axis_label(table, "E_k", "kinetic energy"))
        start_at_zero(ax, table["t"])
        ax.set_title("Exercise 1: kinetic energy under the random force and drag")
        ax.legend(loc="best")
        figs.save(fig, "ex1_kinetic_energy")


def draw_ex2(figs, summary):
    results = summary.get("results", {})
    p = summary.get("parameters", {})
    parts = [k for k in "abcd" if k in results]
    if not parts:
        raise PlotError("%s/summary.json has no results for parts a-d" % figs.out_dir)
    names = {"a": ["a_motion.csv"], "b": ["b_energy.csv"], "c": ["c_damped.csv", "c_decay.csv"], "d": ["d_rotation.csv"]}
    if "b" in results:
        for integrator in sorted(results["b"].get("largest_dt_under_tolerance", {})):
            names["b"].append("b_dt_sweep_%s.csv" % integrator)
    tables = need(figs.out_dir, [n for k in parts for n in names[k]])
    dt = fmt(p.get("dt", float("nan")))

    if "a" in parts:
        plot_positions_vs_time(figs, tables[names["a"][0]], "ex2_a_motion",
                               "Exercise 2 a): two particles released at rest (dt = %s)" % dt)
    if "b" in parts:
        b = results["b"]
        plot_energies(figs, tables[names["b"][0]], "ex2_b_energy",
                      "Exercise 2 b): energies, undamped ($\\kappa_d$ = 0, dt = %s)" % dt)
        fig, ax = plt.subplots()
        markers = {"leapfrog": "o", "euler": "s"}
        any_sweep = None
        for integrator, r in sorted(b.get("largest_dt_under_tolerance", {}).items()):
            table = tables["b_dt_sweep_%s.csv" % integrator]
            any_sweep = table
            x, y = table["dt"], table["energy_variation_per_oscillation"]
            ok = np.isfinite(y) & (y > 0)
            pretty = {"leapfrog": "leap-frog", "euler": "explicit Euler"}.get(integrator, integrator.replace("_", " "))
            line, = ax.loglog(x[ok], y[ok], marker=markers.get(integrator, "^"), ms=4, label=pretty)
            if np.any(~np.isfinite(y)):
                first = float(np.min(x[~np.isfinite(y)]))
                ax.axvline(first, color=line.get_color(), ls=":", lw=1)
                ax.annotate("%s: energy diverges\nfrom dt = %s " % (pretty, fmt(first, 3)),
                            (first, 0.03), xycoords=("data", "axes fraction"), ha="right", va="bottom",
                            color=line.get_color(), fontsize=8)
            if "largest_dt" in r:
                ax.plot(r["largest_dt"], b.get("tolerance", 0.01), marker="*", ms=14, color=line.get_color(),
                        mec="black", ls="none",
                        label="largest dt under tolerance, %s: %s" % (pretty, fmt(r["largest_dt"], 3)))
        if "tolerance" in b:
            ax.axhline(b["tolerance"], color="tab:red", ls="--", lw=1,
                       label="tolerance %s %% per oscillation" % fmt(100 * b["tolerance"]))
        ax.set_xlabel(axis_label(any_sweep, "dt"))
        ax.set_ylabel(axis_label(any_sweep, "energy_variation_per_oscillation"))
        ax.set_title("Exercise 2 b): energy variation per oscillation against dt")
        # Below the axes: inside, it would cover Euler's curve or the leap-frog line.
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize=8)
        fig.set_size_inches(7.0, 5.4)
        figs.save(fig, "ex2_b_dt_sweep")
    if "c" in parts:
        c = results["c"]
        damped = tables[names["c"][0]]
        plot_energies(figs, damped, "ex2_c_energy",
                      "Exercise 2 c): energies, damped ($\\kappa_d$ = %s, dt = %s)"
                      % (fmt(c.get("kd", p.get("damped_kd", float("nan")))), dt))
        if damped.has("spring_length"):
            t, r = damped["t"], damped["spring_length"] - p.get("L", 1.0)
            fig, ax = plt.subplots()
            ax.plot(t, r, color="tab:blue", label="$r = |\\mathbf{x}_1-\\mathbf{x}_2| - L$  (t = 0: %s)" % fmt(r[0]))
            if "decay_rate_analytic" in c:
                env = abs(r[0]) * np.exp(-c["decay_rate_analytic"] * t)
                ax.plot(t, env, color="grey", ls="--", lw=1, label="$\\pm |r_0| e^{-(\\kappa_d/m) t}$ (analytic)")
                ax.plot(t, -env, color="grey", ls="--", lw=1)
            frac = c.get("fraction", 0.1)
            ax.axhline(frac * abs(r[0]), color="tab:red", lw=0.8, ls=":")
            ax.axhline(-frac * abs(r[0]), color="tab:red", lw=0.8, ls=":",
                       label="%s %% of the initial amplitude" % fmt(100 * frac))
            by_dt = [e for e in c.get("by_dt", []) if abs(e.get("dt", -1) - p.get("dt", -2)) < 1e-12]
            if by_dt:
                ax.axvline(by_dt[0]["decay_time_numeric"], color="tab:red", lw=1,
                           label="decay time %s (analytic %s)" % (fmt(by_dt[0]["decay_time_numeric"]),
                                                                 fmt(c.get("decay_time_analytic", float("nan")))))
            ax.set_xlabel(axis_label(damped, "t"))
            ax.set_ylabel("spring extension $r$ [%s]" % nice_unit(damped.unit("spring_length")))
            start_at_zero(ax, t)
            ax.set_title("Exercise 2 c): amplitude decay ($\\kappa_d$ = %s, dt = %s)" % (fmt(c.get("kd", 0)), dt))
            ax.legend(loc="upper right", fontsize=8)
            figs.save(fig, "ex2_c_amplitude")
        decay = tables[names["c"][1]]
        fig, ax = plt.subplots()
        ax.semilogx(decay["dt"], decay["decay_time_numeric"], "o-", color="tab:blue", label="leap-frog, numeric")
        analytic = decay["decay_time_analytic"][0] if decay.has("decay_time_analytic") else c.get("decay_time_analytic")
        if analytic is not None:
            ax.axhline(analytic, color="black", ls="--", lw=1,
                       label="analytic $\\ln(10)\\, m/\\kappa_d$ = %s" % fmt(analytic))
        if decay.has("relative_error"):
            for x, y, e in zip(decay["dt"], decay["decay_time_numeric"], decay["relative_error"]):
                ax.annotate("%+.2g %%" % (100 * e), (x, y), textcoords="offset points", xytext=(-4, -13),
                            ha="right" if x == np.max(decay["dt"]) else "left", fontsize=7)
            ax.plot([], [], " ", label="labels: relative error against the analytic time")
        ax.margins(x=0.08, y=0.12)
        ax.set_xlabel(axis_label(decay, "dt"))
        ax.set_ylabel(axis_label(decay, "decay_time_numeric"))
        ax.set_title("Exercise 2 c): time to 10 % amplitude against dt")
        ax.legend(loc="lower left")
        figs.save(fig, "ex2_c_decay_times")
    if "d" in parts:
        d = results["d"]
        rot = tables[names["d"][0]]
        t = rot["t"]
        fig, ax = plt.subplots()
        l1, = ax.plot(t, rot["spring_length"], color="tab:blue",
                      label="%s  (t = 0: %s)" % (symbol("spring_length"), fmt(rot["spring_length"][0])))
        handles = [l1]
        if "equilibrium_length_numeric" in d:
            handles.append(ax.axhline(d["equilibrium_length_numeric"], color="tab:blue", ls=":", lw=1,
                                      label="equilibrium length %s" % fmt(d["equilibrium_length_numeric"])))
        if "L" in p:
            handles.append(ax.axhline(p["L"], color="grey", ls="--", lw=1, label="rest length L = %s" % fmt(p["L"])))
        ax.set_xlabel(axis_label(rot, "t"))
        ax.set_ylabel(axis_label(rot, "spring_length"), color="tab:blue")
        ax.tick_params(axis="y", colors="tab:blue")
        ax2 = ax.twinx()
        ax2.grid(False)
        l2, = ax2.plot(t, rot["angular_velocity"], color="tab:orange",
                       label="%s  (t = 0: %s)" % (symbol("angular_velocity"), fmt(rot["angular_velocity"][0])))
        handles.insert(1, l2)
        ax2.set_ylabel(axis_label(rot, "angular_velocity"), color="tab:orange")
        ax2.tick_params(axis="y", colors="tab:orange")
        # Both axes from 0, with headroom above the curves for the legend.
        ax.set_ylim(0, 1.4 * float(np.max(rot["spring_length"])))
        ax2.set_ylim(0, 1.4 * float(np.max(rot["angular_velocity"])))
        start_at_zero(ax, t)
        ax.set_title("Exercise 2 d): rotating spring, length and angular velocity")
        ax.legend(handles=handles, loc="upper center", ncol=2, fontsize=8)
        figs.save(fig, "ex2_d_length_omega")

        fig, ax = plt.subplots()
        ax.plot(t, rot["angular_momentum"], color="tab:purple",
                label="%s (synchronised velocities, t = 0: %s)" % (symbol("angular_momentum"),
                                                                     fmt(rot["angular_momentum"][0])))
        values = rot["angular_momentum"]
        if rot.has("angular_momentum_half_step"):
            ax.plot(t, rot["angular_momentum_half_step"], color="tab:green", ls="--", label=symbol("angular_momentum_half_step"))
            values = np.concatenate([values, rot["angular_momentum_half_step"]])
        if "angular_momentum_relative_variation" in d:
            ax.plot([], [], " ", label="relative variation %s" % fmt(d["angular_momentum_relative_variation"], 2))
        keep_flat_lines_flat(ax, values)
        ax.set_xlabel(axis_label(rot, "t"))
        ax.set_ylabel(axis_label(rot, "angular_momentum", "angular momentum $\\mathfrak{L}$"))
        start_at_zero(ax, t)
        ax.set_title("Exercise 2 d): angular momentum about the centre of mass")
        ax.legend(loc="lower right", fontsize=8)
        figs.save(fig, "ex2_d_angular_momentum")


def slide_settings(summary, part):
    s = dict(summary.get("parameters", {}))
    s.update(part.get("settings", {}))
    return s


def draw_slide(figs, table, result, settings, stem, title):
    label = "v0 = %s, $\\kappa_s$ = %s, $\\kappa_d$ = %s, g = %s, dt = %s" % tuple(
        fmt(settings.get(k, float("nan"))) for k in ("v0", "ks", "kd", "g", "dt"))
    plot_energies(figs, table, stem + "_energy", "%s: energies\n%s" % (title, label))
    if "friction" in result:
        plot_friction(figs, table, result["friction"], stem + "_vx_cm", floors=result.get("floors"), title=
                      "%s: $v_{x,\\mathrm{cm}}$ and friction fit\n%s" % (title, label))


def plot_mu_sweep(figs, table, results, stem, title, one):
    """A sweep's mu against v0: each floor's run (`one` names it), the mean per speed with its
    standard error, and the fitted slope where the sweep has one."""
    fig, ax = plt.subplots()
    ax.plot(table["v0"], table["mu"], "o", color="tab:blue", alpha=0.4, ms=4, label=one)
    by = [e for e in results.get("by_v0", []) if e.get("mu") is not None]  # a partial sweep may miss speeds
    if by:
        ax.errorbar([e["v0"] for e in by], [e["mu"] for e in by], yerr=[e["mu_error"] for e in by],
                    fmt="s", color="black", capsize=4, label="mean $\\pm$ its standard error")
    vd = results.get("velocity_dependence", {})
    if vd.get("slope_dmu_dv0") is not None:
        ax.plot([], [], " ", label="d$\\mu$/d$v_0$ = %s, 95 %% CI [%s, %s]" % (
            fmt(vd["slope_dmu_dv0"], 2), fmt(vd["ci95"][0], 2), fmt(vd["ci95"][1], 2)))
    ax.set_xlabel(axis_label(table, "v0", "initial velocity $v_0$"))
    ax.set_ylabel(axis_label(table, "mu", "friction coefficient $\\mu$"))
    ax.set_ylim(0, None)
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    figs.save(fig, stem)


def draw_ex3(figs, summary):
    results = summary.get("results", {})
    if results.get("mode") == "sweep" or "by_v0" in results:
        table = need(figs.out_dir, ["sweep.csv"])["sweep.csv"]
        plot_mu_sweep(figs, table, results, "ex3_mu_vs_v0", "Exercise 3: friction coefficient against initial velocity",
                      "one surface (seed)")
        return
    table = need(figs.out_dir, ["ex3.csv"])["ex3.csv"]
    settings = slide_settings(summary, results)
    draw_slide(figs, table, results, settings, "ex3", "Exercise 3 (microscopic object)")


def draw_ex4(figs, summary):
    results = summary.get("results", {})
    parts = [k for k in "abc" if k in results]
    if not parts:
        raise PlotError("%s/summary.json has no results for parts a-c" % figs.out_dir)
    what = {"a": "damped", "b": "stiff", "c": "dropped and spinning"}
    for k in parts:
        if results[k].get("mode") == "sweep":  # --sweep: mu against v0 over the floors
            table = need(figs.out_dir, ["%s_sweep.csv" % k])["%s_sweep.csv" % k]
            plot_mu_sweep(figs, table, results[k], "ex4_%s_mu_vs_v0" % k,
                          "Exercise 4 %s), %s: friction coefficient against initial velocity" % (k, what[k]),
                          "one floor (seed)")
            continue
        table = need(figs.out_dir, ["%s.csv" % k])["%s.csv" % k]
        draw_slide(figs, table, results[k], slide_settings(summary, results[k]), "ex4_%s" % k,
                   "Exercise 4 %s), macroscopic, %s" % (k, what[k]))


def draw_bonus2(figs, summary):
    """Bonus exercise 2: the marble's height and the net's lowest point with the bounces and the
    static equilibrium; the energy ledger; the momentum ledger."""
    results = summary.get("results", {})
    table = need(figs.out_dir, ["marble.csv"])["marble.csv"]
    t = table["t"]
    radius = summary.get("settings", {}).get("marble_radius", float("nan"))

    fig, ax = plt.subplots()
    ax.plot(t, table["y_marble"] - radius, color="tab:orange", label="marble's lowest point $y - R$")
    ax.plot(t, table["y_lowest_net"], color="tab:blue", label="lowest net particle")
    for k, b in enumerate(results.get("bounces", [])):
        ax.axvline(b["impact_time"], color="gray", linewidth=0.6, linestyle=":",
                   label="impacts (apparent restitution %s)" % ", ".join(
                       fmt(x["apparent_restitution"], 2) for x in results["bounces"]) if k == 0 else None)
    st = results.get("static")
    if st:
        ax.axhline(st["marble_y"] - radius, color="black", linestyle="--", linewidth=1,
                   label="static equilibrium: marble %s, net %s" % (fmt(st["marble_y"] - radius, 3),
                                                                    fmt(st["lowest_net_y"], 3)))
        ax.axhline(st["lowest_net_y"], color="black", linestyle="--", linewidth=1)
    if results.get("settle_time") is not None:
        ax.axvline(results["settle_time"], color="tab:green", linewidth=1,
                   label="settled at t = %s" % fmt(results["settle_time"], 3))
    ax.set_xlabel(axis_label(table, "t"))
    ax.set_ylabel(axis_label(table, "y_marble", "height"))
    start_at_zero(ax, t)
    ax.set_title("Bonus 2: marble in the net, largest sag %s" % fmt(results.get("largest_sag", float("nan")), 3))
    ax.legend(loc="upper right", fontsize=7)
    figs.save(fig, "bonus2_height")

    fig, (ax, res) = plt.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    books = [("E_k", "kinetic", "tab:blue"), ("E_gravity", "gravity", "tab:green"),
             ("E_spring", "springs", "tab:orange"), ("W_damping", "dissipated by damping and drag", "tab:red"),
             ("W_contact", "lost in inelastic contacts", "tab:purple"),
             ("E_contact_discretisation", "added by the discrete contact", "tab:gray"),
             ("E_balance", "balance (sum - added)", "black")]
    for name, text, colour in books:
        ax.plot(t, table[name], color=colour, label=text)
    ax.set_ylabel(axis_label(table, "E_k", "energy"))
    ax.set_title("Bonus 2: energy ledger")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.45 * (hi - lo))  # headroom for the legend
    ax.legend(loc="upper center", ncol=3, fontsize=7)
    ledgers = results.get("ledgers", {})
    res.plot(t, table["E_balance"] - table["E_balance"][0], color="black")
    res.set_ylabel("balance $- E(0)$ [%s]" % nice_unit(table.unit("E_balance")), fontsize=8)
    res.set_xlabel(axis_label(table, "t"))
    res.set_title("largest |balance - E(0)| %s of %s" % (fmt(ledgers.get("max_energy_residual", float("nan")), 2),
                                                         fmt(ledgers.get("initial_energy", float("nan")))), fontsize=8)
    start_at_zero(res, t)
    figs.save(fig, "bonus2_energy")

    fig, (ax, res) = plt.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    p0 = table["Py"][0]
    ax.plot(t, table["Py"] - p0, color="black", label="$P_y - P_y(0)$, marble and free net")
    ax.plot(t, table["Jy_gravity"], color="tab:green", label="$J_{y,\\mathrm{gravity}}$")
    ax.plot(t, table["Jy_border"], color="tab:blue", label="$J_{y,\\mathrm{border}}$ (reaction of the fixed border)")
    ax.plot(t, table["Jy_drag"], color="tab:red", label="$J_{y,\\mathrm{drag}}$")
    ax.set_ylabel(axis_label(table, "Py", "momentum, impulse"))
    ax.set_title("Bonus 2: momentum ledger")
    ax.legend(loc="best", fontsize=7)
    nonzero = table["momentum_residual"] > 0.0  # t = 0 is exactly 0: no point on a log axis
    res.semilogy(t[nonzero], table["momentum_residual"][nonzero], color="black")
    res.set_ylabel("residual", fontsize=8)
    res.set_title("$|P - P(0) - J_\\mathrm{gravity} - J_\\mathrm{border} - J_\\mathrm{drag}|$ [%s], largest %s"
                  % (nice_unit(table.unit("momentum_residual")),
                     fmt(results.get("ledgers", {}).get("max_momentum_residual", float("nan")), 2)), fontsize=8)
    res.set_xlabel(axis_label(table, "t"))
    start_at_zero(res, t)
    figs.save(fig, "bonus2_momentum")


def draw_bonus3(figs, summary):
    """Bonus exercise 3: E_k(t) and the pressure against theory (a); T against the box side (b)."""
    results = summary.get("results", {})
    if "a" not in results and "b" not in results:
        raise PlotError("%s/summary.json has no results for parts a or b" % figs.out_dir)
    if "a" in results:
        a = results["a"]
        table = need(figs.out_dir, ["a_energy_pressure.csv"])["a_energy_pressure.csv"]
        fig, ax = plt.subplots()
        e0 = a.get("kinetic_energy_initial_J", table["E_k"][0])
        ax.plot(table["t"], table["E_k"], color=COLOURS["E_k"], marker=".",
                label="%s  (t = 0: %s J; largest relative change %s)"
                % (symbol("E_k"), fmt(e0), fmt(a.get("kinetic_energy_max_relative_change", float("nan")), 2)))
        keep_flat_lines_flat(ax, table["E_k"])
        ax.set_xlabel(axis_label(table, "t"))
        ax.set_ylabel(axis_label(table, "E_k", "total kinetic energy"))
        start_at_zero(ax, table["t"])
        ax.set_title("Bonus 3 a): kinetic energy of %d molecules, elastic collisions"
                     % summary.get("parameters", {}).get("particles", 0))
        ax.legend(loc="best")
        figs.save(fig, "bonus3_a_kinetic_energy")

        fig, ax = plt.subplots()
        measured = [("wall impulse, Eq. 36", "pressure_wall_Pa"), ("collision virial", "pressure_virial_Pa")]
        for k, (name, key) in enumerate(measured):
            mean, error = a[key], a[key + "_error"]
            ax.errorbar([k], [mean], yerr=[error], fmt="o", capsize=6, color="black")
            ax.annotate("%s\n%s +- %s Pa" % (name, fmt(mean, 6), fmt(error, 2)), (k, mean),
                        textcoords="offset points", xytext=(12, -4), fontsize=8)
        theory = [("N k T / V (ideal, centre volume)", "pressure_ideal_Pa", "tab:blue"),
                  ("N k T / L^3 (wall-to-wall volume)", "pressure_ideal_wall_to_wall_volume_Pa", "tab:gray"),
                  ("+ second virial B2 = 2 pi sigma^3 / 3", "pressure_second_virial_Pa", "tab:orange"),
                  ("Carnahan-Starling", "pressure_carnahan_starling_Pa", "tab:red"),
                  ("hard spheres in this closed box", "pressure_finite_box_Pa", "tab:green")]
        for name, key, colour in theory:
            if key in a:
                ax.axhline(a[key], color=colour, linestyle="--", linewidth=1, label="%s: %s Pa" % (name, fmt(a[key], 6)))
        ax.set_xlim(-0.5, 2.5)
        ax.set_xticks([])
        ax.set_ylabel("pressure $P$ [Pa]")
        ax.set_title("Bonus 3 a): pressure at T = %s K, %d blocks" % (fmt(a["temperature_K"]), a["blocks"]))
        ax.legend(loc="lower right", fontsize=7)
        figs.save(fig, "bonus3_a_pressure")
    if "b" in results:
        b = results["b"]
        table = need(figs.out_dir, ["b_temperature.csv"])["b_temperature.csv"]
        fig, ax = plt.subplots()
        ax.plot(table["L"], table["T"], color="black", label="measured $T = 2 E_k / (3 N k)$, u = %s m/s"
                % fmt(b["wall_speed_m_per_s"]))
        ax.plot(table["L"], table["T_adiabat_ideal"], color="tab:blue", linestyle="--",
                label="ideal adiabat $T V^{2/3}$ = const (x %s)" % fmt(b["ratio_adiabat_ideal"]))
        ax.plot(table["L"], table["T_adiabat_hard_spheres"], color="tab:red", linestyle=":",
                label="hard-sphere adiabat (x %s)" % fmt(b["ratio_adiabat_hard_spheres"]))
        ax.set_xlabel(axis_label(table, "L", "box side $L$ (wall to wall)"))
        ax.set_ylabel(axis_label(table, "T", "temperature $T$"))
        ax.invert_xaxis()
        ax.set_title("Bonus 3 b): compression from 64 V, T rises by %s" % fmt(b["ratio"]))
        ax.legend(loc="best")
        figs.save(fig, "bonus3_b_temperature")
        if results.get("b_sweep"):
            sweep = need(figs.out_dir, ["b_sweep.csv"])["b_sweep.csv"]
            fig, ax = plt.subplots()
            ax.semilogx(sweep["u/v_thermal"], sweep["T_final/T_0"], "o-", color="black", label="measured")
            ax.axhline(sweep["adiabat_hard_spheres"][0], color="tab:red", linestyle=":", label="hard-sphere adiabat")
            ax.axhline(sweep["adiabat_ideal"][0], color="tab:blue", linestyle="--", label="ideal adiabat")
            ax.set_xlabel("wall speed / thermal speed $u / \\sqrt{kT_0/m}$")
            ax.set_ylabel("$T_\\mathrm{final} / T_0$")
            ax.set_title("Bonus 3 b): heating against the wall speed")
            ax.legend(loc="best")
            figs.save(fig, "bonus3_b_sweep")


def draw_bonus1(figs, summary):
    """bonus1_slide3d: a single 3D slide like ex3/ex4, or the sweep's mu per floor."""
    results = summary.get("results", {})
    floor = summary.get("parameters", {}).get("floor", "spheres")
    if results.get("mode") == "sweep":
        table = need(figs.out_dir, ["sweep.csv"])["sweep.csv"]
        plot_mu_sweep(figs, table, results, "bonus1_mu_sweep",
                      "Bonus exercise 1: friction coefficient of the 3D object on %s" % floor, "one floor (seed)")
        return
    table = need(figs.out_dir, ["slide3d.csv"])["slide3d.csv"]
    draw_slide(figs, table, results, slide_settings(summary, results), "bonus1",
               "Bonus exercise 1 (3D object on %s)" % floor)


DRAWERS = {"ex1_random": draw_ex1, "ex2_spring": draw_ex2, "ex3_micro": draw_ex3, "ex4_macro": draw_ex4,
           "bonus1_slide3d": draw_bonus1, "bonus2_marble": draw_bonus2, "bonus3_gas": draw_bonus3}


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="plot.py", description="Draw the exercise report's figures from an app's output folder.")
    parser.add_argument("out_dir", metavar="OUT_DIR", help="folder an app wrote (with summary.json)")
    parser.add_argument("--to", dest="fig_dir", metavar="FIG_DIR", help="where figures go (default OUT_DIR/plots)")
    parser.add_argument("--format", choices=("png", "pdf"), default="png", help="file format (default png)")
    args = parser.parse_args(argv)  # exits 2 on bad arguments
    try:
        if not os.path.isdir(args.out_dir):
            raise PlotError("%s is not a folder" % args.out_dir)
        summary_path = os.path.join(args.out_dir, "summary.json")
        if not os.path.isfile(summary_path):
            raise PlotError("%s has no summary.json; is it an app's output folder (e.g. build/out/ex2_spring)?"
                            % args.out_dir)
        try:
            with open(summary_path, "r", encoding="utf-8") as f:
                summary = json.load(f)
        except ValueError as error:
            raise PlotError("%s is not valid JSON: %s" % (summary_path, error))
        app = summary.get("app") if isinstance(summary, dict) else None
        if app not in DRAWERS:
            raise PlotError("%s: app %r is not one this tool draws (%s)" % (summary_path, app, ", ".join(DRAWERS)))
        style()
        figs = Figures(args.out_dir, args.fig_dir or os.path.join(args.out_dir, "plots"), args.format)
        DRAWERS[app](figs, summary)
    except (PlotError, OSError) as error:
        sys.stderr.write("plot.py: error: %s\n" % error)
        return 1
    for path in figs.written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
