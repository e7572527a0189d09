// The instruction sets of the run-time selected vector kernels. The build stays baseline x86-64,
// and a few hot kernels (the pose product of Pose<double>, the all-monomial product of
// Multivector<double>; detail/kernels/) are also compiled for AVX2/FMA or AVX-512F with target
// attributes and chosen by what the processor has. Every kernel has a portable scalar twin, and
// the tests run each supported kernel against it.
#pragma once

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

// Whether the vector kernels are compiled at all: on x86-64 with GCC 12 or later, or clang 14 or
// later. Both have what the kernels use: target attributes with the x86 intrinsics, vector_size
// types with element-wise arithmetic, comparisons and ?:, __builtin_shufflevector (in GCC since
// 12), #pragma GCC unroll and __builtin_cpu_supports. Elsewhere only the scalar twins are built
// (instruction_set_compiled says which).
#if defined(__x86_64__) && ((defined(__clang__) && __clang_major__ >= 14) || \
                            (!defined(__clang__) && defined(__GNUC__) && __GNUC__ >= 12))
#define G4MOTION_HAVE_VECTOR_EXTENSIONS 1
#else
#define G4MOTION_HAVE_VECTOR_EXTENSIONS 0
#endif

// The functions that dispatch to the kernels (Pose::product_with, Multivector::product) and the
// steps of a flattened vectorized product (multivector.hpp) are inlined into their callers, so
// that a product costs one call, of the kernel: GCC 12 does so by itself (its flatten is
// recursive); clang 14 does not (its flatten inlines one level only, and the written-out scalar
// product of the generic branch exceeds its inlining threshold: the pose product then took three
// calls and about 25% longer).
#if defined(__clang__)
#define G4MOTION_DETAIL_INLINE_DISPATCH __attribute__((always_inline))
#else
#define G4MOTION_DETAIL_INLINE_DISPATCH
#endif

namespace g4motion {

/// Instruction sets the kernels are written for, in increasing width.
enum class InstructionSet { generic = 0, avx2_fma = 1, avx512 = 2 };

/// The widest instruction set the kernels may use as set by the environment variable G4MOTION_ISA
/// ("generic", "avx2" or "avx512"; unset or empty: no limit), so that the kernels can be compared
/// on one machine. Any other value is an error (std::invalid_argument naming the variable).
inline InstructionSet instruction_set_limit() {
  static const InstructionSet limit = [] {
    const char* value = std::getenv("G4MOTION_ISA");
    const std::string_view v = value ? value : "";
    if (v.empty() || v == "avx512") return InstructionSet::avx512;
    if (v == "avx2") return InstructionSet::avx2_fma;
    if (v == "generic") return InstructionSet::generic;
    throw std::invalid_argument(
        "G4MOTION_ISA must be one of generic, avx2, avx512 (or unset); got '" + std::string(v) +
        "'");
  }();
  return limit;
}

/// Whether this build compiled the kernels for `isa` (the compiler's part; what the processor and
/// G4MOTION_ISA allow is instruction_set_supported): generic always, avx2_fma and avx512 when
/// G4MOTION_HAVE_VECTOR_EXTENSIONS.
constexpr bool instruction_set_compiled(InstructionSet isa) noexcept {
  return isa == InstructionSet::generic || G4MOTION_HAVE_VECTOR_EXTENSIONS;
}

/// The widest instruction set whose kernels this build compiled.
constexpr InstructionSet widest_compiled_instruction_set() noexcept {
  return instruction_set_compiled(InstructionSet::avx512) ? InstructionSet::avx512
                                                          : InstructionSet::generic;
}

#define G4MOTION_DETAIL_STRINGIFY_(x) #x
#define G4MOTION_DETAIL_STRINGIFY(x) G4MOTION_DETAIL_STRINGIFY_(x)
/// The compiler that built the kernels, e.g. "clang 14.0.6" or "GCC 12.2.0", for reports next to
/// instruction_set_compiled.
constexpr std::string_view kernel_compiler() noexcept {
#if defined(__clang__)
  return "clang " G4MOTION_DETAIL_STRINGIFY(__clang_major__) "." G4MOTION_DETAIL_STRINGIFY(
      __clang_minor__) "." G4MOTION_DETAIL_STRINGIFY(__clang_patchlevel__);
#elif defined(__GNUC__)
  return "GCC " G4MOTION_DETAIL_STRINGIFY(__GNUC__) "." G4MOTION_DETAIL_STRINGIFY(
      __GNUC_MINOR__) "." G4MOTION_DETAIL_STRINGIFY(__GNUC_PATCHLEVEL__);
#else
  return "unknown compiler";
#endif
}
#undef G4MOTION_DETAIL_STRINGIFY
#undef G4MOTION_DETAIL_STRINGIFY_

namespace instruction_set_detail {
/// Whether the kernels may use AVX-512F: the processor and its operating system support it and
/// G4MOTION_ISA allows it (checked once).
inline bool avx512f_usable() {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
  static const bool has =
      __builtin_cpu_supports("avx512f") && instruction_set_limit() >= InstructionSet::avx512;
  return has;
#else
  return false;
#endif
}
/// Whether the kernels may use AVX2 and FMA (as avx512f_usable).
inline bool avx2_fma_usable() {
#if G4MOTION_HAVE_VECTOR_EXTENSIONS
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                          instruction_set_limit() >= InstructionSet::avx2_fma;
  return has;
#else
  return false;
#endif
}
}  // namespace instruction_set_detail

/// Whether the kernels may use `isa` here: the processor and its operating system support it and
/// G4MOTION_ISA allows it (checked once). generic is always supported.
inline bool instruction_set_supported(InstructionSet isa) {
  switch (isa) {
    case InstructionSet::generic: return true;
    case InstructionSet::avx2_fma: return instruction_set_detail::avx2_fma_usable();
    case InstructionSet::avx512: return instruction_set_detail::avx512f_usable();
  }
  return false;
}

namespace instruction_set_detail {
/// The choice of best_instruction_set (out of line, so that the callers of the products that
/// dispatch on it stay small enough for clang to inline them).
[[gnu::noinline]] inline InstructionSet choose_best_instruction_set() {
  return avx512f_usable()    ? InstructionSet::avx512
         : avx2_fma_usable() ? InstructionSet::avx2_fma
                             : InstructionSet::generic;
}
}  // namespace instruction_set_detail

/// The widest instruction set the kernels may use here (chosen once).
inline InstructionSet best_instruction_set() {
  static const InstructionSet best = instruction_set_detail::choose_best_instruction_set();
  return best;
}

/// "generic", "avx2_fma" or "avx512".
inline const char* instruction_set_name(InstructionSet isa) {
  switch (isa) {
    case InstructionSet::generic: return "generic";
    case InstructionSet::avx2_fma: return "avx2_fma";
    case InstructionSet::avx512: return "avx512";
  }
  return "?";
}

}  // namespace g4motion
