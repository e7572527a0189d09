#!/usr/bin/env python3
"""Timing of the g4motion Python module.

Times BezierMotion.sample over 10^6 parameters (one call: the loop runs in C++ without the GIL),
BezierMotion.poses(n=10^6) (the poses alone, by the uniform sampler) and the per-call overhead of a single evaluate(t) (timeit), on a degree-4 Bézier motion, for
comparison with the C++ Google benchmark motion_sample/bezier_n4_1e6.

    PYTHONPATH=build/<dir>/python python3 experiments/python/timing.py [--n N] [--repeat R]
"""

import argparse
import sys
import time
import timeit

import numpy as np

import g4motion


def quartic(seed=4):
    """A degree-4 Bézier motion through seeded random unit poses (r, a, γ)."""
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(5):
        a = rng.normal(size=3)
        poses.append(g4motion.Pose.from_position_axis_angle(rng.uniform(-3, 3, 3), a, rng.uniform(0.1, 3.0)).coefficients)
    return g4motion.BezierMotion(np.array(poses))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10**6, help="parameters per sample call (default 10^6)")
    parser.add_argument("--repeat", type=int, default=5, help="repetitions; the best is reported")
    args = parser.parse_args(argv)

    motion = quartic()
    ts = np.linspace(0.0, 1.0, args.n)

    best = float("inf")
    for _ in range(args.repeat):
        start = time.perf_counter()
        out = motion.sample(ts)
        best = min(best, time.perf_counter() - start)
    assert out["pose"].shape == (args.n, 8)
    print(f"sample({args.n} parameters), degree 4: best of {args.repeat}: {best * 1e3:.1f} ms "
          f"({best / args.n * 1e9:.1f} ns per parameter; pose, position, velocity, angular velocity, axis, angle)")

    # The poses alone by the uniform sampler: what motion_sample/bezier_n4_1e6 times in C++.
    best_poses = float("inf")
    for _ in range(args.repeat):
        start = time.perf_counter()
        poses = motion.poses(n=args.n)
        best_poses = min(best_poses, time.perf_counter() - start)
    assert poses.shape == (args.n, 8)
    print(f"poses(n={args.n}), degree 4 (uniform sampler, as motion_sample/bezier_n4_1e6): best of "
          f"{args.repeat}: {best_poses * 1e3:.1f} ms ({best_poses / args.n * 1e9:.1f} ns per pose)")

    # The pose alone through evaluate: Python call overhead plus one Bernstein sum.
    timer = timeit.Timer("m.evaluate(0.37)", globals={"m": motion})
    calls, _ = timer.autorange()
    per_call = min(timer.repeat(repeat=args.repeat, number=calls)) / calls
    print(f"evaluate(t), one call: {per_call * 1e9:.0f} ns")

    # For scale: a Python call that does nothing in C++ (the binding's floor).
    timer = timeit.Timer("m.degree", globals={"m": motion})
    calls, _ = timer.autorange()
    floor = min(timer.repeat(repeat=args.repeat, number=calls)) / calls
    print(f"property access (m.degree), one call: {floor * 1e9:.0f} ns")
    return 0


if __name__ == "__main__":
    sys.exit(main())
