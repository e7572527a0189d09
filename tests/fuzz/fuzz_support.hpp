// Shared pieces of the libFuzzer targets of tests/fuzz/ (docs/fuzzing.md): the entry point every
// target defines, and how a target reports a finding. A finding is anything the readers promise
// not to do — an exception that is not an io::Error, a broken property (a solve that misses its
// constraints, a non-finite sample, a round trip that changes a value): the target prints what
// and aborts, which libFuzzer records as a crash (and the replay test, tests/fuzz/replay_main.cpp,
// as a failure). Expected failures (io::Error and its subclasses) are not findings.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace g4motion::fuzz {

/// Prints "fuzz finding: <what>" on standard error and aborts.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// A finding for an exception of an unexpected type: its dynamic type and message.
[[noreturn]] inline void unexpected_exception(const char* during, const std::exception& e) {
  finding(std::string(during) + ": unexpected exception " + typeid(e).name() + ": " + e.what());
}

/// The same double, bit for bit (-0 differs from 0; a NaN only equals the same NaN).
inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

/// The input as text.
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace g4motion::fuzz
