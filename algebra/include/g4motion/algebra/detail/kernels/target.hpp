// Common ground of the vector kernels (detail/kernels/): whether they are compiled
// (G4MOTION_HAVE_VECTOR_EXTENSIONS, instruction_set.hpp) and the intrinsics they use. The kernels
// take plain arrays that their callers fill, and know nothing of the library's types.
#pragma once

#include "g4motion/algebra/instruction_set.hpp"

#if G4MOTION_HAVE_VECTOR_EXTENSIONS
#include <immintrin.h>
#endif

