#!/usr/bin/python3
"""Figures of `g4motion compare --figures` (experiments/cli/compare.cpp).

usage: compare_figures.py DIR

Reads DIR/results.csv, DIR/run.json (the roles of the methods) and, if present,
DIR/profiles.json, and writes into DIR/figures/:
  <problem>.png      for every problem of profiles.json (spec runs): the reference-point paths of
                     the methods overlaid in 3D with a few body frames (the tips of the unit body
                     axes at 5 parameters), and the speed and angular-speed profiles against t;
  energy_ratios.png  the distribution over the problems of each method's covariant-acceleration
                     energy ratio to the reference optimum (energy_ratio); when it was not run, the
                     ratio to the path reference's energy on the same problem instead (the axis
                     label says which).
A partial merge (run.json: "partial") says "partial: X of N problems" in every title.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def problem_figure(problem, out):
    fig = plt.figure(figsize=(13, 4.5))
    ax3 = fig.add_subplot(1, 3, 1, projection="3d")
    axs = fig.add_subplot(1, 3, 2)
    axw = fig.add_subplot(1, 3, 3)
    for k, m in enumerate(problem["methods"]):
        colour = "C%d" % (k % 10)
        p = m["position"]
        ax3.plot([q[0] for q in p], [q[1] for q in p], [q[2] for q in p], color=colour,
                 label=m["method"], linewidth=1.2)
        n = len(p)
        for i in sorted({0, n // 4, n // 2, (3 * n) // 4, n - 1}):
            for axis in m["axes"]:
                ax3.plot([p[i][0], axis[i][0]], [p[i][1], axis[i][1]], [p[i][2], axis[i][2]],
                         color=colour, linewidth=0.6, alpha=0.7)
        axs.plot(m["t"], m["speed"], color=colour, label=m["method"])
        axw.plot(m["t"], m["angular_speed"], color=colour, label=m["method"])
    ax3.set_title("reference point paths and body frames")
    ax3.legend(fontsize=7, loc="upper left")
    axs.set_title("speed of the reference point")
    axs.set_xlabel("t")
    axw.set_title("angular speed |Omega|")
    axw.set_xlabel("t")
    fig.suptitle("problem %s" % problem["problem"])
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def holder(roles, role):
    """The method of the run that holds `role` (run.json "roles"), or None."""
    names = roles.get(role, [])
    return names[0] if names else None


def partial_note(run):
    """ "partial: X of N problems" for a partial merge (run.json), else "". """
    if not run.get("partial"):
        return ""
    return "partial: %d of %d problems" % (run["problems"], run["n"])


def ratio_figure(rows, roles, out, note=""):
    methods = []
    for r in rows:
        if r["method"] not in methods:
            methods.append(r["method"])
    has_optimum = any(r["energy_ratio"] for r in rows)
    optimum = holder(roles, "reference_optimum")
    reference = holder(roles, "path_reference")
    base = {}
    if not has_optimum:
        for r in rows:
            if r["method"] == reference and r["status"] == "ok":
                base[r["problem"]] = float(r["energy_acc"])
    ratios = {}
    for r in rows:
        if r["status"] != "ok":
            continue
        if has_optimum:
            v = float(r["energy_ratio"]) if r["energy_ratio"] else None
        else:
            b = base.get(r["problem"])
            v = float(r["energy_acc"]) / b if b else None
        if v is not None and v > 0 and math.isfinite(v):
            ratios.setdefault(r["method"], []).append(v)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    shown = [m for m in methods if ratios.get(m)]
    if shown:
        ax.boxplot([ratios[m] for m in shown], vert=False, whis=(0, 100))
        ax.set_yticks(range(1, len(shown) + 1))
        ax.set_yticklabels(["%s (%d)" % (m, len(ratios[m])) for m in shown])
        ax.set_xscale("log")
    else:
        ax.text(0.5, 0.5, "no energy ratios", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("covariant-acceleration energy / " +
                  ("%s's (the optimum)" % optimum if has_optimum else "%s's" % reference))
    ax.set_title("energy ratios over %d problems (box: quartiles, whiskers: min-max)%s"
                 % (len({r["problem"] for r in rows}), "\n" + note if note else ""))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: compare_figures.py DIR")
    d = sys.argv[1]
    figures = os.path.join(d, "figures")
    os.makedirs(figures, exist_ok=True)
    rows = read_rows(os.path.join(d, "results.csv"))
    profiles = os.path.join(d, "profiles.json")
    if os.path.exists(profiles):
        with open(profiles) as f:
            for problem in json.load(f)["problems"]:
                problem_figure(problem, os.path.join(figures, problem["problem"] + ".png"))
    with open(os.path.join(d, "run.json")) as f:
        run = json.load(f)
    ratio_figure(rows, run.get("roles", {}), os.path.join(figures, "energy_ratios.png"),
                 partial_note(run))


if __name__ == "__main__":
    main()
