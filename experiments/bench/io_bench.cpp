// io-layer benchmark (issue 9): io::sample_motion over 10⁶ parameters of a degree-4 Bézier motion —
// pose, position, velocity, axis, angle and world angular velocity from exact derivatives, what
// `g4motion sample` and the Python module's BezierMotion.sample compute per parameter. The Python
// timing script (experiments/python/timing.py) is compared against it.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "g4motion/io/samples.hpp"

namespace {

using g4motion::Pose;
using V = g4motion::Vector3<double>;

constexpr long long kMillion = 1000000;

// Five random unit poses (r, a, γ), as the Python timing script draws them (other random numbers).
std::vector<Pose<double>> quartic_poses() {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3.0, 3.0), angle(0.1, 3.0);
  std::vector<Pose<double>> out;
  for (int i = 0; i < 5; ++i) {
    const V r(u(rng), u(rng), u(rng));
    const V a = V(u(rng), u(rng), u(rng)).normalized();
    out.push_back(Pose<double>::from_position_axis_angle(r, a, angle(rng)));
  }
  return out;
}

void io_sample_1e6(benchmark::State& state) {
  const g4motion::io::AnyMotion motion = g4motion::BezierMotion<double>(quartic_poses(), 0.0, 1.0);
  const std::vector<double> ts = g4motion::io::uniform_parameters(0.0, 1.0, kMillion);
  std::vector<g4motion::io::MotionSample> out(ts.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < ts.size(); ++i)
      out[i] = g4motion::io::sample_motion(motion, ts[i], V::Zero());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kMillion));
}

const bool registered = [] {
  benchmark::RegisterBenchmark("io_sample/bezier_n4_1e6", io_sample_1e6)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
