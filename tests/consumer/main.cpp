// A user of g4motion (tests/consumer/): a clamped B-spline motion through five poses with end
// velocities (fitting::interpolate_bspline; Mullineux, Cripps & Cross 2018, Section 6, with the
// knots of Piegl & Tiller eq. (9.22)), checked against its own constraints, with a few poses and
// world angular velocities printed, and the vector-kernel instruction set chosen at run time.
// Exit status 0 only if every pose is met and both end velocities (reference-point velocity and
// angular velocity, from g4motion::kinematics with the body point written as Eigen users write
// it, Eigen::Vector3d::Zero()) are met to 1e-9.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "g4motion/algebra/instruction_set.hpp"
#include "g4motion/algebra/pose.hpp"
#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/motion/kinematics.hpp"

namespace {

using g4motion::Pose;
using V3 = g4motion::Vector3<double>;

double pose_error(const Pose<double>& a, const Pose<double>& b) {
  double e = 0;
  for (int q = 0; q < 8; ++q) e = std::max(e, std::abs(a[q] - b[q]));
  return e;
}

int run() {
  const double tolerance = 1e-9;
  // Five poses (r, a, γ) at non-uniform parameters: a screw-like path about a tilted axis.
  const std::vector<double> t{0.0, 0.7, 1.5, 2.2, 3.0};
  const V3 axis = V3(0.2, -0.3, 1.0).normalized();
  std::vector<Pose<double>> poses;
  for (double ti : t)
    poses.push_back(Pose<double>::from_position_axis_angle(V3(std::cos(ti), std::sin(ti), 0.4 * ti),
                                                           axis, 0.5 * ti));
  const g4motion::fitting::Twist start{V3(0.0, 1.0, 0.4), V3(0.0, 0.1, 0.5)};
  const g4motion::fitting::Twist end{V3(-0.2, -1.0, 0.4), V3(0.1, 0.0, 0.5)};

  const g4motion::BSplineMotion<double> m =
      g4motion::fitting::interpolate_bspline(t, poses, start, end);

  std::printf("instruction set: %s\n",
              g4motion::instruction_set_name(g4motion::best_instruction_set()));
  // What this compiler built into the consumer: the kernels are in g4motion's headers, so they are
  // compiled by the consumer's compiler (GCC 12+ and clang 14+ compile them all).
  std::printf("compiled kernels: up to %s (%s)\n",
              g4motion::instruction_set_name(g4motion::widest_compiled_instruction_set()),
              std::string(g4motion::kernel_compiler()).c_str());
  std::printf("degree %d, %zu control poses, domain [%g, %g]\n", m.degree(),
              m.control_poses().size(), m.t0(), m.t1());

  double worst_pose = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    worst_pose = std::max(worst_pose, pose_error(m.evaluate(t[k]), poses[k]));

  double worst_velocity = 0;
  const std::array<const g4motion::fitting::Twist*, 2> twists{&start, &end};
  const std::array<double, 2> ends{t.front(), t.back()};
  for (std::size_t i = 0; i < 2; ++i) {
    // The reference point is the body origin (BSplineOptions::reference_point default).
    const auto k = g4motion::kinematics(m, ends[i], Eigen::Vector3d::Zero());
    worst_velocity = std::max(worst_velocity, (k.velocity - twists[i]->velocity).norm());
    worst_velocity =
        std::max(worst_velocity, (k.angular_velocity_world - twists[i]->angular_velocity).norm());
  }

  for (double u : {0.0, 0.5, 1.5, 2.6, 3.0}) {
    const Pose<double> s = m.evaluate(u);
    const V3 w = g4motion::angular_velocity_world(s, m.derivative(u, 1));
    std::cout << "t = " << u << ": S = " << s << "; omega = (" << w.x() << ", " << w.y() << ", "
              << w.z() << ")\n";
  }

  std::printf("max pose error %.3g, max end velocity error %.3g (tolerance %g)\n", worst_pose,
              worst_velocity, tolerance);
  if (!(worst_pose <= tolerance) || !(worst_velocity <= tolerance)) {
    std::printf("consumer: FAILED\n");
    return 1;
  }
  std::printf("consumer: OK\n");
  return 0;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 2;
  }
}
