// The motion layer in one include.
#pragma once

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/common.hpp"
#include "g4motion/motion/dual.hpp"
#include "g4motion/motion/finite_difference.hpp"
#include "g4motion/motion/invariance.hpp"
#include "g4motion/motion/kinematics.hpp"
#include "g4motion/motion/point_trajectory.hpp"
#include "g4motion/motion/slerp.hpp"
