#!/usr/bin/python3
"""Figures for the Mullineux, Cripps & Cross (2018) reproduction package.

usage: /usr/bin/python3 scripts/figures.py RESULTS.json FIGDIR

Reads the results.json that `g4motion reproduce` writes and draws, for each example, the 3D path
of the reference point of the Bezier motion, the slerp motion and the matrix-method baseline on
the same control poses, and of the methods the paper compares with (results.json "samples":
built from the same constraints, each with its legend "label"), with the body
frames of the Bezier motion at t = i/n (thick), its frames at a few samples (thin) and the control
poses' own frames (dashed). Writes FIGDIR/<example>.png.

For the extension beyond the paper (results.json "extensions", "zero_end_accelerations": an
example solved again with zero end accelerations), draws the speed |v(t)| of the reference point
and the angular speed |Omega(t)| of the example's motion and of the new one, side by side, with
their peaks marked. Writes FIGDIR/<its "figure">.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
# The three curves of the comparison section, then the comparison methods of results.json's
# "samples" (each with its "label"), in the order of the file, in the styles of COMPARISON_STYLES.
SECTION = (("bezier", "Bezier (this paper)", "black", "-"),
           ("slerp", "slerp", "tab:orange", "--"),
           ("matrix", "matrix method (polar)", "tab:purple", ":"))
COMPARISON_STYLES = (("tab:cyan", "-."), ("tab:olive", (0, (5, 1))), ("tab:brown", "-"),
                     ("tab:pink", "--"), ("tab:gray", ":"))


def curves(samples):
    """(key, label, colour, style) of every path to draw."""
    out = [c for c in SECTION if c[0] in samples]
    others = [k for k in samples
              if k not in [c[0] for c in SECTION] and isinstance(samples[k], dict)
              and "label" in samples[k]]
    for i, key in enumerate(others):
        colour, style = COMPARISON_STYLES[i % len(COMPARISON_STYLES)]
        out.append((key, samples[key]["label"], colour, style))
    return out


def draw_frame(ax, origin, axes, scale, width, style="-"):
    for k, tip in enumerate(axes):
        d = [(tip[i] - origin[i]) * scale for i in range(3)]
        ax.plot([origin[0], origin[0] + d[0]], [origin[1], origin[1] + d[1]],
                [origin[2], origin[2] + d[2]], color=AXIS_COLOURS[k], lw=width, ls=style)


def set_equal(ax, pts):
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    mid = [(lo[i] + hi[i]) / 2 for i in range(3)]
    half = max(max(hi[i] - lo[i] for i in range(3)) / 2, 1e-9)
    for i, setter in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
        setter(mid[i] - half, mid[i] + half)


def figure(name, ex, path):
    samples = ex["samples"]
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(111, projection="3d")
    pts = []
    for key, label, colour, style in curves(samples):  # a failed method is not in samples
        ref = samples[key]["reference"]
        pts += ref
        ax.plot([p[0] for p in ref], [p[1] for p in ref], [p[2] for p in ref],
                color=colour, ls=style, lw=2 if key == "bezier" else 1.5, label=label)
    span = max(max(p[i] for p in pts) - min(p[i] for p in pts) for i in range(3))
    scale = 0.08 * span  # the body axes are unit vectors; draw them at a visible length
    bez = samples["bezier"]
    n = len(bez["reference"])
    for j in range(0, n, max(1, (n - 1) // 10)):
        draw_frame(ax, bez["reference"][j], [bez["axes"][k][j] for k in range(3)], scale, 0.7)
    for f in ex["frames"]:
        draw_frame(ax, f["motion_origin"], f["motion_axes"], scale, 2.5)
        draw_frame(ax, f["control_pose_origin"], f["control_pose_axes"], scale, 1.0, "--")
        pts.append(f["control_pose_origin"])
    cps = [f["control_pose_origin"] for f in ex["frames"]]
    ax.plot([p[0] for p in cps], [p[1] for p in cps], [p[2] for p in cps], "o", color="grey",
            ms=4, label="control poses (dashed frames)")
    set_equal(ax, pts)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    worst = ex["comparison"]
    ax.set_title(f"{name}: degree {ex['degree']}; thick frames: Bezier motion at t = i/n\n"
                 f"max |Bezier - slerp| = {worst['max_deviation_bezier_slerp']:.3g}, "
                 f"max |Bezier - matrix| = {worst['max_deviation_bezier_matrix']:.3g}", fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def accelerations_figure(ext, path):
    t = ext["t"]
    motions = (("original", f"{ext['example']} (the paper's motion), degree "
                f"{ext['original']['degree']}", "black", "-"),
               ("zero_end_accelerations", "zero end accelerations (a = 0, α = 0), degree "
                f"{ext['zero_end_accelerations']['degree']}", "tab:red", "--"))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, peak, ylabel in ((axes[0], "speed", "peak_speed", "speed |v(t)|"),
                                  (axes[1], "angular_speed", "peak_angular_speed",
                                   "angular speed |Ω(t)|")):
        for m, label, colour, style in motions:
            ax.plot(t, ext[m][key], color=colour, ls=style, lw=2, label=label)
            p = ext[m][peak]
            ax.plot([p["t"]], [p["value"]], "o", color=colour, ms=5)
        ax.set_xlabel("t")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    worst = ext["worst_end_acceleration"]["original"]
    fig.suptitle(f"{ext['example']}: the same poses and velocities with zero end accelerations "
                 f"(extension beyond the paper)\nthe paper's motion has |a| up to "
                 f"{worst['acceleration']:.3g}, |α| up to {worst['angular_acceleration']:.3g} "
                 f"at its ends; dots: peaks", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        results = json.load(f)
    os.makedirs(argv[2], exist_ok=True)
    for name, ex in results["examples"].items():
        figure(name, ex, os.path.join(argv[2], name + ".png"))
    ext = results.get("extensions", {}).get("zero_end_accelerations")
    if ext is not None:
        accelerations_figure(ext, os.path.join(argv[2], ext["figure"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
