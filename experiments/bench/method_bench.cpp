// Every registered comparison method (fitting/methods.hpp), on the paper's examples with the
// default body (a unit cube of unit mass at the reference point):
//   motion_eval/<method>_n4        S(t) of its motion for example 3 (three poses, velocities at
//                                  both ends: the G4 Bézier motion has degree n = 4) at 1024
//                                  parameters in turn, through AnyMotion (what the comparison
//                                  evaluates);
//   construct/<method>_example1, construct/<method>_example3   one construction.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "g4motion/fitting/methods.hpp"
#include "paper_problems.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;

void eval(benchmark::State& state, const AnyMotion& motion) {
  std::vector<double> ts(1024);
  for (std::size_t i = 0; i < ts.size(); ++i)
    ts[i] = motion.t0() + (motion.t1() - motion.t0()) * (static_cast<double>(i) + 0.5) / 1024.0;
  std::size_t i = 0;
  for (auto _ : state) {
    Pose<double> s = motion.evaluate(ts[i++ & 1023]);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

void construct(benchmark::State& state, const Method& method, const CompareProblem& problem) {
  for (auto _ : state) {
    MethodOutput out = method.construct(problem);
    benchmark::DoNotOptimize(out);
  }
}

// Registered before main (Google Benchmark's main runs what is registered).
const bool kRegistered = [] {
  const CompareProblem example1{"example1", bench::example1(), Body{}};
  const CompareProblem example3{"example3", bench::example3(), Body{}};
  for (const Method& m : method_registry()) {
    benchmark::RegisterBenchmark(
        ("motion_eval/" + m.name + "_n4").c_str(),
        [&m, example3](benchmark::State& s) { eval(s, m.construct(example3).motion); });
    for (const CompareProblem& p : {example1, example3})
      benchmark::RegisterBenchmark(("construct/" + m.name + "_" + p.name).c_str(),
                                   [&m, p](benchmark::State& s) { construct(s, m, p); })
          ->Unit(benchmark::kMicrosecond);
  }
  return true;
}();

}  // namespace
