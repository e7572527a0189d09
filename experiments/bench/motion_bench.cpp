// Motion-layer benchmarks: pose evaluation of Bézier (n = 3, 4, 8), slerp (n = 4) and
// B-spline (d = 3) motions, pose + velocity + Ω, 10⁶ uniform samples, and the reference cost of
// writing 10⁶ poses to memory.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "g4motion/motion/motion.hpp"

namespace {

using g4motion::Pose;
using V = g4motion::Vector3<double>;

std::vector<Pose<double>> poses(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose<double>> out;
  Pose<double> p;
  for (int i = 0; i < count; ++i) {
    out.push_back(p);
    V axis(u(rng), u(rng), u(rng));
    axis.normalize();
    p = p * Pose<double>::from_position_axis_angle(V(u(rng), u(rng), u(rng)), axis, 0.8 * (u(rng) + 1.0));
  }
  return out;
}

std::vector<double> parameters(std::size_t n) {
  std::vector<double> ts(n);
  for (std::size_t i = 0; i < n; ++i) ts[i] = (static_cast<double>(i) + 0.5) / static_cast<double>(n);
  return ts;
}

template <class Motion>
void eval(benchmark::State& state, const Motion& m) {
  const auto ts = parameters(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    Pose<double> s = m.evaluate(ts[i++ & 1023]);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

void bezier_eval(benchmark::State& state, int n) { eval(state, g4motion::BezierMotion<double>(poses(n + 1, 1))); }

void slerp_eval(benchmark::State& state, int n) { eval(state, g4motion::SlerpMotion<double>(poses(n + 1, 1))); }

void bspline_eval(benchmark::State& state) {
  eval(state, g4motion::BSplineMotion<double>::clamped_uniform(poses(8, 1), 3));
}

void bezier_velocity(benchmark::State& state) {
  const g4motion::BezierMotion<double> m(poses(5, 1));
  const auto ts = parameters(1024);
  const V x(0.3, 0.2, -0.1);
  std::size_t i = 0;
  for (auto _ : state) {
    const double t = ts[i++ & 1023];
    const Pose<double> s = m.evaluate(t);
    const Pose<double> ds = m.derivative(t, 1);
    V v = g4motion::point_velocity(s, ds, x);
    V w = g4motion::angular_velocity_world(s, ds);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(v);
    benchmark::DoNotOptimize(w);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

constexpr std::size_t kMillion = 1'000'000;

void bezier_sample_1e6(benchmark::State& state) {
  const g4motion::BezierMotion<double> m(poses(5, 1));
  std::vector<Pose<double>> out(kMillion);
  for (auto _ : state) {
    m.sample_uniform(std::span<Pose<double>>(out));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kMillion));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * kMillion * sizeof(Pose<double>)));
}

void memory_write_poses_1e6(benchmark::State& state) {
  std::vector<Pose<double>> out(kMillion);
  Pose<double> p = poses(2, 3)[1];
  for (auto _ : state) {
    for (std::size_t i = 0; i < kMillion; ++i) {
      out[i] = p;
      p[0] += 1e-9;  // a different value each time, so the loop writes what a sampler would
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kMillion));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * kMillion * sizeof(Pose<double>)));
}

const bool registered = [] {
  benchmark::RegisterBenchmark("motion_eval/bezier_n3", bezier_eval, 3);
  benchmark::RegisterBenchmark("motion_eval/bezier_n4", bezier_eval, 4);
  benchmark::RegisterBenchmark("motion_eval/bezier_n8", bezier_eval, 8);
  benchmark::RegisterBenchmark("motion_eval/slerp_n4", slerp_eval, 4);
  benchmark::RegisterBenchmark("motion_eval/bspline_d3", bspline_eval);
  benchmark::RegisterBenchmark("motion_velocity/bezier_n4", bezier_velocity);
  benchmark::RegisterBenchmark("motion_sample/bezier_n4_1e6", bezier_sample_1e6)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("memory_write/poses_1e6", memory_write_poses_1e6)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
