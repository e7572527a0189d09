#!/usr/bin/env python3
"""The paper's example 1 (Mullineux, Cripps & Cross 2018, Section 6) from Python.

Solves the cubic Bézier motion of example 1 (its ready spec papers/mullineux2018/specs/example1.json) with
g4motion.solve, samples it with exact derivatives and plots the speed |v| of the reference point
and the angular speed |Ω| against t into a PNG.

    PYTHONPATH=build/<dir>/python python3 experiments/python/example1.py [OUT.png] [--n N]
"""

import argparse
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import g4motion  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPEC = ROOT / "papers" / "mullineux2018" / "specs" / "example1.json"


def example1_spec(path=SPEC):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="example1_speeds.png", help="the PNG to write")
    parser.add_argument("--n", type=int, default=401, help="number of samples (default 401)")
    parser.add_argument("--spec", default=str(SPEC), help="the solve spec (default: example 1's)")
    args = parser.parse_args(argv)

    spec = example1_spec(args.spec)
    motion = g4motion.solve(spec)
    s = motion.sample(n=args.n)
    speed = np.linalg.norm(s["velocity"], axis=1)
    angular_speed = np.linalg.norm(s["angular_velocity"], axis=1)

    # The end constraints, checked (they are the point of Theorem 5.1).
    for i, p in ((0, spec["poses"][0]), (-1, spec["poses"][-1])):
        assert np.allclose(s["velocity"][i], p["velocity"], atol=1e-9)
        assert np.allclose(s["angular_velocity"][i], p["angular_velocity"], atol=1e-9)

    print(motion)
    for row in motion.control_poses:
        print("  " + str(g4motion.Pose(row)))
    print(f"speed: min {speed.min():.6g}, max {speed.max():.6g}; "
          f"angular speed: min {angular_speed.min():.6g}, max {angular_speed.max():.6g}")

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(s["t"], speed, label="speed |v| of the reference point")
    ax.plot(s["t"], angular_speed, label="angular speed |Ω|")
    ax.set_xlabel("t")
    ax.set_ylabel("per unit parameter")
    ax.set_title("Example 1 (Mullineux, Cripps & Cross 2018): cubic Bézier motion")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
