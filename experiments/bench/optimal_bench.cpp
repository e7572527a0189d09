// The reference optimum's options (fitting/optimal_motion.hpp): its construction on the paper's
// example 1 without the half-step solve that the discretisation error needs (method_bench.cpp
// times it with, as the comparison runs it), and the search over the homotopy classes alone (no
// other method's motion as a start) on example 3 and on the turn of 150° against Ω = −3 about the
// turn's axis (two classes solved; the long way round wins). Target: a 1000-problem suite (2–5
// poses) with the optimum in under 5 minutes on 2 cores, i.e. about 0.5 s per problem per core.
#include <benchmark/benchmark.h>

#include <numbers>

#include "g4motion/fitting/optimal_motion.hpp"
#include "paper_problems.hpp"

namespace {

using namespace g4motion;
using namespace g4motion::fitting;

void run(benchmark::State& state, const MotionProblem& problem, bool half_step) {
  OptimalMotionOptions o;
  o.half_step = half_step;
  int iterations = 0, solves = 0;
  for (auto _ : state) {
    const OptimalMotionResult r = zefran_kumar(problem, o);
    iterations = r.solve.iterations;
    solves = r.class_solves;
    benchmark::DoNotOptimize(r.energy);
  }
  state.counters["ceres_iterations"] = iterations;  // of the winner's coarse solve
  state.counters["class_solves"] = solves;
}

MotionProblem turn150() {
  const bench::V3 z = bench::V3::UnitZ();
  return MotionProblem{
      {PoseConstraint{0, Pose<double>::identity(), Twist{bench::V3::Zero(), -3 * z}},
       PoseConstraint{1, Pose<double>::rotation(z, 150 * std::numbers::pi / 180),
                      Twist{bench::V3::Zero(), -3 * z}}}};
}

void optimum_example1_single(benchmark::State& state) { run(state, bench::example1(), false); }
BENCHMARK(optimum_example1_single)
    ->Name("construct/zefran_kumar_example1_no_half_step")
    ->Unit(benchmark::kMillisecond);

void optimum_example3_alone(benchmark::State& state) { run(state, bench::example3(), true); }
BENCHMARK(optimum_example3_alone)
    ->Name("construct/zefran_kumar_example3_own_starts")
    ->Unit(benchmark::kMillisecond);

void optimum_turn150(benchmark::State& state) { run(state, turn150(), true); }
BENCHMARK(optimum_turn150)->Name("construct/zefran_kumar_turn150")->Unit(benchmark::kMillisecond);

}  // namespace
