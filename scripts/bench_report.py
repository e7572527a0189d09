#!/usr/bin/env python3
"""Turns Google Benchmark JSON into the tables of docs/speed.md: each speed target as a ratio of two
benchmarks measured in the same run (medians of the repetitions, real time).

Usage: bench_report.py MAIN.json [LIMITED.json ...] — each further file is a run of the algebra
benchmarks with the kernels limited by G4MOTION_ISA (recorded in its context), reported as the
algebra targets under that limit."""
import json
import sys

# (description, numerator, denominator, comparison, limit)
RATIOS = [
    ("pose product: g4motion / Eigen Isometry3d", "pose_product/g4motion",
     "pose_product/eigen_isometry3d", "<=", 1.0),
    ("batched point transform (4096 points): g4motion / Eigen", "point_transform_batch/g4motion",
     "point_transform_batch/eigen_isometry3d", "<=", 1.2),
    ("exact Laurent<double> multivector product / fast product",
     "pose_product/exact_laurent_double", "pose_product/g4motion", "<=", 30.0),
    ("exact Laurent<rational> multivector product / fast product",
     "pose_product/exact_laurent_rational", "pose_product/g4motion", None, None),
    ("slerp n=4 evaluation / Bezier n=4 evaluation", "motion_eval/slerp_n4",
     "motion_eval/bezier_n4", ">=", 20.0),
    ("10^6 Bezier samples / writing 10^6 poses", "motion_sample/bezier_n4_1e6",
     "memory_write/poses_1e6", "<=", 2.0),
    ("Ceres end fit / closed-form end construction", "end_construction/ceres_fit",
     "end_construction/closed_form", None, None),
]
ABSOLUTE = [("interpolate_bspline/1e6", 1.0)]  # seconds

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def load(path):
    with open(path) as f:
        data = json.load(f)
    times = {}
    for b in data["benchmarks"]:
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        times[name] = b["real_time"] * UNIT[b.get("time_unit", "ns")]
    return data.get("context", {}), times


def fmt(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def limited_runs(paths):
    if not paths:
        return
    print("\nThe algebra targets again, each in its own run with the kernels limited by G4MOTION_ISA:\n")
    print("| G4MOTION_ISA | pose product / Eigen (<= 1) | point batch / Eigen (<= 1.2) | "
          "exact / fast product (<= 30) | kernels |")
    print("|---|---|---|---|---|")
    for path in paths:
        context, t = load(path)
        def ratio(num, den):
            return f"{t[num] / t[den]:.3g}" if num in t and den in t else "not measured"
        print(f"| `{context.get('g4motion_isa_limit', '?')}` "
              f"| {ratio('pose_product/g4motion', 'pose_product/eigen_isometry3d')} "
              f"| {ratio('point_transform_batch/g4motion', 'point_transform_batch/eigen_isometry3d')} "
              f"| {ratio('pose_product/exact_laurent_double', 'pose_product/g4motion')} "
              f"| `{context.get('g4motion_kernels', '?')}` |")


def main():
    context, t = load(sys.argv[1])
    print(f"Measured {context.get('date', '')} on {context.get('num_cpus', '?')} CPUs "
          f"({context.get('library_build_type', '')} benchmark library), medians of repetitions.")
    print(f"Kernels chosen at run time: `{context.get('g4motion_kernels', '?')}`.\n")
    print("| benchmark | time |")
    print("|---|---|")
    for name in sorted(t):
        print(f"| `{name}` | {fmt(t[name])} |")
    print("\n| target | ratio | goal | met |")
    print("|---|---|---|---|")
    for desc, num, den, op, limit in RATIOS:
        if num not in t or den not in t:
            print(f"| {desc} | not measured | | |")
            continue
        r = t[num] / t[den]
        if op is None:
            print(f"| {desc} | {r:.3g} | (reported) | |")
            continue
        ok = r <= limit if op == "<=" else r >= limit
        print(f"| {desc} | {r:.3g} | {op} {limit:g} | {'yes' if ok else 'NO'} |")
    for name, limit in ABSOLUTE:
        if name in t:
            print(f"| `{name}` wall time | {fmt(t[name])} | < {limit:g} s | "
                  f"{'yes' if t[name] < limit else 'NO'} |")
    limited_runs(sys.argv[2:])


if __name__ == "__main__":
    main()
