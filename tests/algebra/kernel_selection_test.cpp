// Which run-time kernels (instruction_set.hpp, detail/kernels/) a build compiles and selects,
// whatever the compiler: a build that silently keeps only the scalar twins (as clang builds once
// did, about 2× slower in the pose product) fails here. The expected selection is worked out
// from the processor and G4MOTION_ISA directly, not through instruction_set.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string_view>
#include <utility>
#include <vector>

#include "g4motion/algebra/instruction_set.hpp"
#include "g4motion/algebra/pose.hpp"
#include "support/random.hpp"

namespace g4motion {
namespace {

using P = Pose<double>;

/// The widest instruction set this processor has for the kernels, asked of the processor itself.
InstructionSet processor_instruction_set() {
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx512f")) return InstructionSet::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    return InstructionSet::avx2_fma;
#endif
  return InstructionSet::generic;
}

/// The cap of G4MOTION_ISA as this test reads it (the test suites run once per value; unset or
/// empty: none).
InstructionSet environment_cap() {
  const char* value = std::getenv("G4MOTION_ISA");
  const std::string_view v = value ? value : "";
  return v == "generic" ? InstructionSet::generic
         : v == "avx2"  ? InstructionSet::avx2_fma
                        : InstructionSet::avx512;
}

/// What the selection must be in a build that compiled every kernel.
InstructionSet expected_instruction_set() {
  return std::min(processor_instruction_set(), environment_cap());
}

// The compilers the project supports on x86-64 (GCC 12+, clang 14+) compile every vector kernel,
// and say so.
TEST(KernelSelection, SupportedCompilersBuildEveryVectorKernel) {
  EXPECT_TRUE(instruction_set_compiled(InstructionSet::generic));
#if defined(__x86_64__) && ((defined(__clang__) && __clang_major__ >= 14) || \
                            (!defined(__clang__) && defined(__GNUC__) && __GNUC__ >= 12))
  EXPECT_TRUE(instruction_set_compiled(InstructionSet::avx2_fma)) << kernel_compiler();
  EXPECT_TRUE(instruction_set_compiled(InstructionSet::avx512)) << kernel_compiler();
  EXPECT_EQ(widest_compiled_instruction_set(), InstructionSet::avx512) << kernel_compiler();
#else
  GTEST_SKIP() << "not x86-64 with GCC 12+ or clang 14+: " << kernel_compiler();
#endif
#if defined(__clang__)
  EXPECT_EQ(kernel_compiler().substr(0, 6), "clang ");
#elif defined(__GNUC__)
  EXPECT_EQ(kernel_compiler().substr(0, 4), "GCC ");
#endif
}

// On a processor with AVX2/FMA (or AVX-512F) and without G4MOTION_ISA=generic, the selected
// kernels are the vector ones, the widest the processor and the cap allow.
TEST(KernelSelection, TheWidestKernelTheProcessorAndTheCapAllowIsSelected) {
  const InstructionSet expected = expected_instruction_set();
  EXPECT_EQ(best_instruction_set(), expected)
      << "selected " << instruction_set_name(best_instruction_set()) << ", processor has "
      << instruction_set_name(processor_instruction_set()) << ", G4MOTION_ISA cap "
      << instruction_set_name(environment_cap()) << ", built by " << kernel_compiler();
  for (const InstructionSet isa :
       {InstructionSet::generic, InstructionSet::avx2_fma, InstructionSet::avx512}) {
    EXPECT_EQ(instruction_set_supported(isa), isa <= expected) << instruction_set_name(isa);
  }
  if (processor_instruction_set() != InstructionSet::generic &&
      environment_cap() != InstructionSet::generic) {
    EXPECT_NE(best_instruction_set(), InstructionSet::generic) << "built by " << kernel_compiler();
  }
}

// Each vector kernel of the pose product is what product_with runs under its name, not the
// written-out product: the kernels sum in another order with fused multiply-adds, so on random
// elements their doubles differ from product_generic's in the last bits for a sizeable share of
// pairs (while agreeing to rounding). operator* runs the selected one; with G4MOTION_ISA=generic
// (or no vector unit) it is product_generic bit for bit.
TEST(KernelSelection, PoseProductRunsTheSelectedKernel) {
  constexpr int kPairs = 1000;
  std::mt19937_64 rng(91);
  std::vector<std::pair<P, P>> pairs;
  for (int trial = 0; trial < kPairs; ++trial) {
    const P a = test::random_even_element<double>(rng, 2.0);
    pairs.emplace_back(a, test::random_even_element<double>(rng, 2.0));
  }
  for (const InstructionSet isa : {InstructionSet::avx2_fma, InstructionSet::avx512}) {
    if (!instruction_set_supported(isa)) continue;
    SCOPED_TRACE(instruction_set_name(isa));
    int differing = 0;
    for (const auto& [a, b] : pairs) {
      const double diff = test::max_abs_diff(P::product_with(isa, a, b), P::product_generic(a, b));
      EXPECT_LT(diff, 1e-14);
      differing += diff != 0.0;
    }
    EXPECT_GT(differing, kPairs / 10) << "built by " << kernel_compiler();
  }
  int operator_differing = 0;
  for (const auto& [a, b] : pairs) {
    EXPECT_EQ(test::max_abs_diff(a * b, P::product_with(best_instruction_set(), a, b)), 0.0);
    operator_differing += test::max_abs_diff(a * b, P::product_generic(a, b)) != 0.0;
  }
  if (expected_instruction_set() == InstructionSet::generic) {
    EXPECT_EQ(operator_differing, 0);
  } else {
    EXPECT_GT(operator_differing, kPairs / 10) << "built by " << kernel_compiler();
  }
}

}  // namespace
}  // namespace g4motion
