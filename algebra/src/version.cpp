#include "g4motion/algebra/version.hpp"

namespace g4motion {
const char* version() { return "0.1.0"; }
}  // namespace g4motion
