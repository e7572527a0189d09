// The sign rules (see sign_rule.hpp).
#include "g4motion/fitting/sign_rule.hpp"

#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>

namespace g4motion::fitting {

const char* sign_rule_name(PoseSignRule rule) {
  switch (rule) {
    case PoseSignRule::given:
      return "given";
    case PoseSignRule::least_energy:
      return "least_energy";
    case PoseSignRule::continuous:
      return "continuous";
  }
  return "given";
}

std::optional<PoseSignRule> sign_rule_of_name(std::string_view name) {
  for (const PoseSignRule r : {PoseSignRule::given, PoseSignRule::least_energy, PoseSignRule::continuous})
    if (name == sign_rule_name(r)) return r;
  return std::nullopt;
}

namespace {

/// +1 when s is its own canonical_sign, else −1.
double canonical_factor(const Pose<double>& s) {
  const Quaternion<double> qa = s.real_quat();
  for (const double q : {qa.w, qa.x, qa.y, qa.z}) {
    if (q > 0) return 1.0;
    if (q < 0) return -1.0;
  }
  return 1.0;  // a zero rotor part: no transform (Pose::normalized refuses it)
}

}  // namespace

Pose<double> canonical_sign(const Pose<double>& s) { return s * canonical_factor(s); }

double aligned_sign(const Pose<double>& a, const Pose<double>& b) {
  return canonical_factor(a.reverse() * b);
}

namespace {

/// Negates poses k+1, …, N for every interval k with flips[k] set.
MotionProblem flipped(const MotionProblem& base, const std::vector<bool>& flips) {
  MotionProblem q = base;
  bool negate = false;
  for (std::size_t k = 1; k < q.poses.size(); ++k) {
    if (flips[k - 1]) negate = !negate;
    if (negate) q.poses[k].pose = -q.poses[k].pose;
  }
  return q;
}

/// The energy of one pattern, +∞ where the construction throws or the energy is not finite.
double energy_of(const SignEnergy& energy, const MotionProblem& q) {
  try {
    const double e = energy(q);
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  } catch (const std::exception&) {
    return std::numeric_limits<double>::infinity();
  }
}

}  // namespace

SignChoice choose_signs(const MotionProblem& problem, PoseSignRule rule, const SignEnergy& energy) {
  SignChoice out;
  if (rule == PoseSignRule::given) {
    out.problem = problem;
  } else {
    // The continuous pattern of the canonical representatives: a function of the transforms.
    MotionProblem continuous = problem;
    for (PoseConstraint& c : continuous.poses) c.pose = canonical_sign(c.pose);
    continuous.poses = apply_sign_rule(continuous.poses, SignRule::continuous);
    out.problem = continuous;
    const std::size_t intervals = problem.poses.empty() ? 0 : problem.poses.size() - 1;
    if (rule == PoseSignRule::least_energy && intervals > 0) {
      double best = energy_of(energy, continuous);
      out.constructions = 1;
      std::vector<bool> best_flips(intervals, false);
      if (problem.poses.size() <= kExhaustiveSignPoses) {
        for (std::uint32_t mask = 1; mask < (std::uint32_t{1} << intervals); ++mask) {
          std::vector<bool> flips(intervals);
          for (std::size_t k = 0; k < intervals; ++k) flips[k] = ((mask >> k) & 1U) != 0;
          const double e = energy_of(energy, flipped(continuous, flips));
          ++out.constructions;
          if (e < best) {
            best = e;
            best_flips = flips;
          }
        }
      } else {
        for (std::size_t k = 0; k < intervals; ++k) {
          std::vector<bool> flips = best_flips;
          flips[k] = !flips[k];
          const double e = energy_of(energy, flipped(continuous, flips));
          ++out.constructions;
          if (e < best) {
            best = e;
            best_flips = flips;
          }
        }
      }
      out.problem = flipped(continuous, best_flips);
    }
  }
  for (std::size_t k = 0; k + 1 < out.problem.poses.size(); ++k)
    out.interval_signs.push_back(
        static_cast<int>(aligned_sign(out.problem.poses[k].pose, out.problem.poses[k + 1].pose)));
  return out;
}

}  // namespace g4motion::fitting
