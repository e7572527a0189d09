#pragma once
namespace g4motion {
/// The library version string.
const char* version();
}  // namespace g4motion
