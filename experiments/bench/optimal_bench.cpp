// The reference optimum's options (fitting/optimal_motion.hpp): its construction on the paper's
// example 1 without the half-step solve that the discretisation error needs (method_bench.cpp
// times it with, as the comparison runs it). Target: a 1000-problem suite (2–5 poses) with the
// optimum in under 5 minutes on 2 cores, i.e. about 0.5 s per problem per core.
#include <benchmark/benchmark.h>

#include "g4motion/fitting/optimal_motion.hpp"
#include "paper_problems.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;

void optimum_example1_single(benchmark::State& state) {
  OptimalMotionOptions o;
  o.half_step = false;
  int iterations = 0;
  for (auto _ : state) {
    const OptimalMotionResult r = zefran_kumar(bench::example1(), o);
    iterations = r.solve.iterations;
    benchmark::DoNotOptimize(r.energy);
  }
  state.counters["ceres_iterations"] = iterations;
}
BENCHMARK(optimum_example1_single)
    ->Name("construct/zefran_kumar_example1_no_half_step")
    ->Unit(benchmark::kMillisecond);

}  // namespace
