// The size limit of a calc program (limits.hpp includes it, so that limits.hpp stays the one list
// of the io limits; this header is calc's, which is built on the algebra alone).
#pragma once

#include <cstddef>

namespace g4motion::io::limits {

/// Bytes of one `g4motion calc` program (calc::kMaxProductWork etc. in calc.hpp bound each
/// product; kMaxCalcProgramWork bounds their sum).
inline constexpr std::size_t kMaxCalcProgramBytes = std::size_t{64} << 10;  // 64 KiB

}  // namespace g4motion::io::limits
