// io-layer benchmark: io::sample_motion over 10⁶ parameters of a degree-4 Bézier motion —
// pose, position, velocity, axis, angle and world angular velocity from exact derivatives, what
// `g4motion sample` and the Python module's BezierMotion.sample compute per parameter. The Python
// timing script (experiments/python/timing.py) is compared against it. And the streamed writers of
// `g4motion sample`: the CSV writer alone on 10⁶ computed samples, and sampling and
// writing together, into a stream that discards the bytes (the cost of the code, not of a disk).
#include <benchmark/benchmark.h>

#include <ostream>
#include <random>
#include <streambuf>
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
  const g4motion::AnyMotion motion = g4motion::BezierMotion<double>(quartic_poses(), 0.0, 1.0);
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

// A stream buffer that counts and discards what is written.
class NullBuffer : public std::streambuf {
 public:
  std::size_t bytes = 0;

 protected:
  std::streamsize xsputn(const char*, std::streamsize n) override {
    bytes += static_cast<std::size_t>(n);
    return n;
  }
  int_type overflow(int_type c) override {
    ++bytes;
    return c;
  }
};

void io_write_csv_1e6(benchmark::State& state) {
  const g4motion::AnyMotion motion = g4motion::BezierMotion<double>(quartic_poses(), 0.0, 1.0);
  const std::vector<double> ts = g4motion::io::uniform_parameters(0.0, 1.0, kMillion);
  std::vector<g4motion::io::MotionSample> samples;
  samples.reserve(ts.size());
  for (double t : ts) samples.push_back(g4motion::io::sample_motion(motion, t, V::Zero()));
  NullBuffer sink;
  std::ostream out(&sink);
  for (auto _ : state) {
    g4motion::io::SampleWriter writer(out, g4motion::io::SampleFormat::csv);
    for (const auto& s : samples) writer.write(s);
    writer.finish();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kMillion));
  state.counters["bytes_per_row"] = static_cast<double>(sink.bytes) / static_cast<double>(state.iterations() * kMillion);
}

// state.range(0): the threads of write_samples (0: the hardware's).
void io_sample_csv_1e6(benchmark::State& state) {
  const g4motion::AnyMotion motion = g4motion::BezierMotion<double>(quartic_poses(), 0.0, 1.0);
  NullBuffer sink;
  std::ostream out(&sink);
  for (auto _ : state)
    g4motion::io::write_samples(out, g4motion::io::SampleFormat::csv, motion,
                                g4motion::io::SampleParameters::uniform(0.0, 1.0, kMillion), V::Zero(),
                                static_cast<int>(state.range(0)));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kMillion));
}

const bool registered = [] {
  benchmark::RegisterBenchmark("io_sample/bezier_n4_1e6", io_sample_1e6)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("io_write/csv_1e6", io_write_csv_1e6)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("io_sample/csv_1e6", io_sample_csv_1e6)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("io_sample/csv_1e6_one_thread", io_sample_csv_1e6)->Arg(1)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
