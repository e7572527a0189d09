// Benchmarks of the fitting layer: the end construction in closed form and by Ceres,
// and clamped cubic B-spline interpolation through 10^6 poses (banded O(N) solve), without and
// with a velocity at every pose.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "g4motion/fitting/ceres_fit.hpp"
#include "g4motion/fitting/interpolation.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;
using V3 = Vector3<double>;

const Pose<double> kS0 = Pose<double>::from_position_axis_angle(V3(1, 1, 1), normalized_axis(V3(2, -1, 4)), 0.459);
const V3 kV(12, -12, -16), kOmega(1, 0.5, -0.6), kP(0.1, 0.2, 0.3);

void end_construction_closed_form(benchmark::State& state) {
  double rate = 4;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rate);
    Pose<double> s1 = end_control_pose(kS0, kP, kV, kOmega, rate);
    benchmark::DoNotOptimize(s1);
  }
}
BENCHMARK(end_construction_closed_form)->Name("end_construction/closed_form");

void end_construction_ceres_fit(benchmark::State& state) {
  for (auto _ : state) {
    EndFitResult r = fit_end_control_pose(kS0, kP, kV, kOmega, 4.0, kS0);
    benchmark::DoNotOptimize(r.s1);
  }
}
BENCHMARK(end_construction_ceres_fit)->Name("end_construction/ceres_fit")->Unit(benchmark::kMicrosecond);

void interpolate_bspline_1e6(benchmark::State& state) {
  const std::size_t n = 1000000;
  std::vector<double> t(n);
  std::vector<Pose<double>> poses(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(n - 1);
    t[i] = s;
    poses[i] = Pose<double>::from_position_axis_angle(V3(std::cos(20 * s), std::sin(20 * s), s), V3(0, 0, 1), 3 * s);
  }
  const Twist start{V3(0, 20, 1), V3(0, 0, 3)}, end{V3(0, 20, 1), V3(0, 0, 3)};
  for (auto _ : state) {
    BSplineMotion<double> m = interpolate_bspline(t, poses, start, end);
    benchmark::DoNotOptimize(m.control_poses().data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
}
BENCHMARK(interpolate_bspline_1e6)->Name("interpolate_bspline/1e6")->Unit(benchmark::kMillisecond);

// The twin with a velocity at every pose: the same 10^6 poses, now with the exact velocities of
// the motion they sample (the body origin moves along r(s) = (cos 20s, sin 20s, s), so
// v = (−20 sin 20s, 20 cos 20s, 1); the rotation is 3s about z, so Ω = (0, 0, 3)): 2·10^6
// conditions and control poses, a banded LU with partial pivoting (interpolation.hpp).
void interpolate_bspline_1e6_with_velocities(benchmark::State& state) {
  const std::size_t n = 1000000;
  std::vector<PoseConstraint> c(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(n - 1);
    c[i].t = s;
    c[i].pose = Pose<double>::from_position_axis_angle(V3(std::cos(20 * s), std::sin(20 * s), s), V3(0, 0, 1), 3 * s);
    c[i].twist = Twist{V3(-20 * std::sin(20 * s), 20 * std::cos(20 * s), 1), V3(0, 0, 3)};
  }
  for (auto _ : state) {
    BSplineMotion<double> m = interpolate_bspline(c);
    benchmark::DoNotOptimize(m.control_poses().data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
}
BENCHMARK(interpolate_bspline_1e6_with_velocities)
    ->Name("interpolate_bspline/1e6_with_velocities")
    ->Unit(benchmark::kMillisecond);

}  // namespace
