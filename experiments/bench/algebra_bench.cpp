// Algebra benchmarks: the fast pose product and batched point transform against
// Eigen's Isometry3d, and the exact Laurent-series multivector product against the fast product.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include <boost/multiprecision/cpp_int.hpp>

#include "g4motion/algebra/exact_pose.hpp"
#include "g4motion/algebra/multivector.hpp"
#include "g4motion/algebra/pose.hpp"

namespace {

using g4motion::Pose;
using V3 = Eigen::Vector3d;

constexpr std::size_t kPool = 1024;

// Which run-time selected kernels these numbers are of, recorded in the JSON context.
[[maybe_unused]] const bool kKernelContext = [] {
  const char* isa = std::getenv("G4MOTION_ISA");
  benchmark::AddCustomContext("g4motion_isa_limit", isa != nullptr && *isa != '\0' ? isa : "none");
  benchmark::AddCustomContext("g4motion_kernels",
                              g4motion::instruction_set_name(g4motion::best_instruction_set()));
  return true;
}();  // poses cycled through, so nothing is constant-folded
constexpr std::size_t kPoints = 4096;

std::vector<Pose<double>> random_poses(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose<double>> out;
  out.reserve(kPool);
  for (std::size_t i = 0; i < kPool; ++i) {
    const V3 axis = V3(u(rng), u(rng), u(rng)).normalized();
    out.push_back(Pose<double>::from_position_axis_angle(V3(u(rng), u(rng), u(rng)) * 5.0, axis,
                                                         3.0 * u(rng)));
  }
  return out;
}

std::vector<V3> random_points() {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<V3> pts(kPoints);
  for (auto& p : pts) p = V3(u(rng), u(rng), u(rng));
  return pts;
}

void pose_product_g4motion(benchmark::State& state) {
  const auto a = random_poses(1), b = random_poses(2);
  std::size_t i = 0;
  for (auto _ : state) {
    Pose<double> c = a[i] * b[i];
    benchmark::DoNotOptimize(c);
    i = (i + 1) & (kPool - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(pose_product_g4motion)->Name("pose_product/g4motion");

void pose_product_eigen(benchmark::State& state) {
  const auto pa = random_poses(1), pb = random_poses(2);
  std::vector<Eigen::Isometry3d> a, b;
  for (std::size_t k = 0; k < kPool; ++k) {
    a.push_back(pa[k].to_isometry());
    b.push_back(pb[k].to_isometry());
  }
  std::size_t i = 0;
  for (auto _ : state) {
    Eigen::Isometry3d c = b[i] * a[i];
    benchmark::DoNotOptimize(c);
    i = (i + 1) & (kPool - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(pose_product_eigen)->Name("pose_product/eigen_isometry3d");

// The same pose products in the exact layer: full 16-blade multivectors with Laurent-series
// coefficients (which keep the ε² terms the fast product drops).
// With Selected the product of the selected kernels (operator*), else the same with the
// all-monomial vector kernels off (the scalar dense table).
template <bool Selected>
void pose_product_exact_double(benchmark::State& state) {
  const auto pa = random_poses(1), pb = random_poses(2);
  std::vector<g4motion::Multivector<double>> a, b;
  for (std::size_t k = 0; k < kPool; ++k) {
    a.push_back(g4motion::to_multivector(pa[k]));
    b.push_back(g4motion::to_multivector(pb[k]));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    using MV = g4motion::Multivector<double>;
    MV c = Selected ? a[i] * b[i] : MV::product(a[i], b[i], g4motion::InstructionSet::generic);
    benchmark::DoNotOptimize(c);
    i = (i + 1) & (kPool - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(pose_product_exact_double<true>)->Name("pose_product/exact_laurent_double");
BENCHMARK(pose_product_exact_double<false>)->Name("pose_product/exact_laurent_double_generic");

// A real use of the exact Multivector<double> product, which decides whether its vector kernels
// (detail/kernels/monomial_product.hpp) earn their keep: Lemma 2.4 of Mullineux, Cripps & Cross
// (2018) evaluated as `g4motion calc --float` and tests/algebra/pose_test.cpp do — for unit even
// U, V and a point P, the weights w(ŪPU) and w(½(ŪPV + V̄PU)) (six products: ŪP and V̄P are
// all-monomial, the products of those with U and V are not). `kernel` is the product the
// benchmark forces; the two variants run in the same binary, so their ratio is the kernels' gain.
void lemma_2_4_double(benchmark::State& state, g4motion::InstructionSet kernel) {
  using MV = g4motion::Multivector<double>;
  const auto pu = random_poses(7), pv = random_poses(8);
  const auto points = random_points();
  std::vector<MV> u, v, p;
  for (std::size_t k = 0; k < kPool; ++k) {
    u.push_back(g4motion::to_multivector(pu[k]));
    v.push_back(g4motion::to_multivector(pv[k]));
    const V3& x = points[k];
    p.push_back(g4motion::point<double>(1.0, x.x(), x.y(), x.z()));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const MV up = MV::product(u[i].reverse(), p[i], kernel);
    const MV vp = MV::product(v[i].reverse(), p[i], kernel);
    const MV upu = MV::product(up, u[i], kernel);
    const MV q = (MV::product(up, v[i], kernel) + MV::product(vp, u[i], kernel)) * 0.5;
    g4motion::Laurent<double> w1 = g4motion::weight(upu), w2 = g4motion::weight(q);
    benchmark::DoNotOptimize(w1);
    benchmark::DoNotOptimize(w2);
    i = (i + 1) & (kPool - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// The other real use: an exact chain of poses S_1 S_2 S_3 S_4 (a body carried through four
// frames), left to right; only the first product has all-monomial operands.
void pose_chain_double(benchmark::State& state, g4motion::InstructionSet kernel) {
  using MV = g4motion::Multivector<double>;
  std::vector<MV> s;
  for (std::uint64_t seed = 11; seed < 15; ++seed) {
    for (const auto& x : random_poses(seed)) s.push_back(g4motion::to_multivector(x));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    MV c = MV::product(s[i], s[kPool + i], kernel);
    c = MV::product(c, s[2 * kPool + i], kernel);
    c = MV::product(c, s[3 * kPool + i], kernel);
    benchmark::DoNotOptimize(c);
    i = (i + 1) & (kPool - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
// Each real use twice, in the same run: NAME/kernels with the selected kernels, NAME/generic with
// the all-monomial vector kernels off.
[[maybe_unused]] const bool kKernelPairs = [] {
  using Use = void (*)(benchmark::State&, g4motion::InstructionSet);
  for (const auto& [name, use] : {std::pair<const char*, Use>{"lemma_2_4_double", lemma_2_4_double},
                                  std::pair<const char*, Use>{"pose_chain_double", pose_chain_double}}) {
    benchmark::RegisterBenchmark((std::string(name) + "/kernels").c_str(), use,
                                 g4motion::best_instruction_set());
    benchmark::RegisterBenchmark((std::string(name) + "/generic").c_str(), use,
                                 g4motion::InstructionSet::generic);
  }
  return true;
}();

void pose_product_exact_rational(benchmark::State& state) {
  using Q = boost::multiprecision::cpp_rational;
  // Random rational poses: rational rotors (Pythagorean half-angle cosines) and translations.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> small(-9, 9), positive(1, 9);
  constexpr std::size_t kRationalPool = 64;
  std::vector<g4motion::Multivector<Q>> a, b;
  for (std::size_t k = 0; k < 2 * kRationalPool; ++k) {
    const Q m(positive(rng)), n(positive(rng));
    const Q c = (m * m - n * n) / (m * m + n * n), sn = 2 * m * n / (m * m + n * n);
    const Pose<Q> rot(c, Q(0), Q(0), Q(0), sn, Q(0), Q(0), Q(0));
    const Pose<Q> tr(Q(1), Q(small(rng), 2), Q(small(rng), 3), Q(small(rng), 5), Q(0), Q(0),
                     Q(0), Q(0));
    (k % 2 ? a : b).push_back(g4motion::to_multivector(rot * tr));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    g4motion::Multivector<Q> c = a[i] * b[i];
    benchmark::DoNotOptimize(c);
    i = (i + 1) % kRationalPool;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(pose_product_exact_rational)->Name("pose_product/exact_laurent_rational");

void point_transform_batch_g4motion(benchmark::State& state) {
  const auto poses = random_poses(3);
  const auto in = random_points();
  std::vector<V3> out(kPoints);
  std::size_t i = 0;
  for (auto _ : state) {
    g4motion::transform_points<double>(poses[i], in, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kPool - 1);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kPoints));
}
BENCHMARK(point_transform_batch_g4motion)->Name("point_transform_batch/g4motion");

void point_transform_batch_eigen(benchmark::State& state) {
  const auto poses = random_poses(3);
  std::vector<Eigen::Isometry3d> isos;
  for (const auto& p : poses) isos.push_back(p.to_isometry());
  const auto in = random_points();
  std::vector<V3> out(kPoints);
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& iso = isos[i];
    for (std::size_t k = 0; k < kPoints; ++k) out[k] = iso * in[k];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    i = (i + 1) & (kPool - 1);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kPoints));
}
BENCHMARK(point_transform_batch_eigen)->Name("point_transform_batch/eigen_isometry3d");

}  // namespace
