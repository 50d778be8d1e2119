#!/usr/bin/python3
"""Draws the contact rules' figures from contact_study's CSV files.

Usage: tools/plot_contacts.py DATA_DIR [OUT_DIR]
Reads DATA_DIR/contact_one_contact.csv and DATA_DIR/contact_long_series.csv (as written by
benchmarks/contact_study) and writes OUT_DIR (default DATA_DIR) /contacts_one_contact.png (one
contact's energy error against dt, log-log, for the spring pair: the energy for mirror and
time-of-impact, and the energy and leap-frog's modified energy for split-step) and
/contacts_long.png (the relative energy drift of the long exercise 3 slide against time, one line
per rule). Columns are found by their headers. Exit 1 when a file or column is missing.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"mirror": dict(color="tab:red", marker="o", markersize=10, markerfacecolor="none"),
         "time-of-impact": dict(color="tab:orange", marker="s"),
         "split-step": dict(color="tab:blue", marker="D")}


def read(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as error:
        sys.exit("plot_contacts.py: %s" % error)


def column(rows, name):
    if rows and name not in rows[0]:
        sys.exit("plot_contacts.py: no column '%s'" % name)
    return [float(r[name]) for r in rows]


def one_contact(rows, out):
    pair = [r for r in rows if r["scene"] == "spring-pair"]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for rule, style in STYLE.items():
        sel = [r for r in pair if r["rule"] == rule]
        if not sel:
            continue
        dt = column(sel, "dt [time]")
        ax.loglog(dt, column(sel, "max |dE| [energy]"), label="%s: E" % rule, **style)
        if rule == "split-step":
            ax.loglog(dt, column(sel, "max |dE~| [energy]"), label="%s: modified energy" % rule, linestyle="--",
                      markerfacecolor="none", color=style["color"], marker=style["marker"])
    ax.set_xlabel("dt [time]")
    ax.set_ylabel("max |E(T) - E(0)| over contact phases [energy]")
    ax.set_title("one contact of a spring pair with a circle")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "contacts_one_contact.png"), dpi=120)


def long_series(rows, out):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for rule, style in STYLE.items():
        sel = [r for r in rows if r["rule"] == rule]
        if not sel:
            continue
        ax.plot(column(sel, "t [time]"), [100 * d for d in column(sel, "drift/E0 [1]")], label=rule,
                color=style["color"])
    ax.axhline(2.0, color="grey", linestyle=":", label="2 %")
    ax.axhline(-2.0, color="grey", linestyle=":")
    ax.set_xlabel("t [time]")
    ax.set_ylabel("(E(t) - E(0)) / E(0) [%]")
    ax.set_title("exercise 3, 5000 circles, v0 = 5, undamped, dt = 0.002, seed 1")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "contacts_long.png"), dpi=120)


def main(argv):
    if len(argv) not in (2, 3):
        sys.stderr.write(__doc__)
        return 2
    data = argv[1]
    out = argv[2] if len(argv) == 3 else data
    os.makedirs(out, exist_ok=True)
    one_contact(read(os.path.join(data, "contact_one_contact.csv")), out)
    long_series(read(os.path.join(data, "contact_long_series.csv")), out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
