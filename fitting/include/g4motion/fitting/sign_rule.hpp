// The sign of a pose, and how a method that depends on it chooses one from the rigid-body problem.
//
// S and −S are one rigid transform (pose.hpp): a problem is rigid-body data (problem.hpp), and the
// motion of every comparison method must not change when a pose is written with the other sign.
// The Lie-group and matrix methods are made so by construction (their legs take the short way,
// the chords of problem.hpp are principal: aligned_sign below). The paper's additive methods —
// the G4 Bézier and B-spline, S(t) = Σ B_i(t) P_i — depend on the signs of the P_i by construction
// (Mullineux, Cripps & Cross 2018, Section 3: S and −S are the same pose, but the sum of S_0 and
// −S_1 is another motion than that of S_0 and S_1), so in a comparison they are handed the poses
// with the signs of a rule that sees only the transforms:
//
//   given         the signs as written (what reproduces the paper's examples).
//   continuous    each pose canonical_sign'd alone, then S_{k+1} ↦ σ S_{k+1} with σ = ±1 so that
//                 ⟨qa_k, qa_{k+1}⟩ ≥ 0 over the rotor part (aligned_sign), for k = 0, 1, …: the
//                 relative rotation of every interval is taken through less than a half turn
//                 (interpolation.hpp's SignRule::continuous on the canonical representatives).
//   least_energy  of the 2^(N−1) patterns of relative signs (one per interval; the first pose's sign
//                 is irrelevant up to the global sign, which no transform sees) the one whose motion
//                 has the least energy (a functional the caller passes: the comparison passes the
//                 method's covariant-acceleration energy of the body). Patterns are enumerated as
//                 flips of the continuous pattern — interval k flipped means poses k+1..N negated —
//                 with the continuous pattern first, and only a strictly smaller energy replaces the
//                 best, so ties go to the continuous pattern. Exhaustive for N ≤
//                 kExhaustiveSignPoses poses (N + 1 ≤ 11: at most 1024 constructions); beyond, one
//                 greedy sweep (N − 1 more constructions): from the continuous pattern, for
//                 k = 0, …, N − 1 in turn flip interval k if that lowers the energy. A pattern whose
//                 construction throws (or gives a non-finite energy) is skipped; when every pattern
//                 does, the continuous pattern is returned (and the method then reports its error).
//
// Every rule but `given` is a function of the transforms alone: each pose is first replaced by its
// canonical_sign representative, so the candidates, their energies and the choice are the same
// (bit for bit) whichever signs the problem was written with.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "g4motion/algebra/pose.hpp"
#include "g4motion/fitting/problem.hpp"

namespace g4motion::fitting {

enum class PoseSignRule { given, least_energy, continuous };

/// "given", "least_energy", "continuous".
const char* sign_rule_name(PoseSignRule rule);
/// The rule of that name, nullopt for any other text.
std::optional<PoseSignRule> sign_rule_of_name(std::string_view name);

/// The least_energy rule enumerates every pattern up to this many poses (file comment).
inline constexpr std::size_t kExhaustiveSignPoses = 11;

/// ±s, the one whose rotor part qa = (s, −b23, b13, −b12) has its first non-zero coefficient, in
/// the order scalar, e23, e13, e12, positive: one representative of the transform.
Pose<double> canonical_sign(const Pose<double>& s);

/// σ = ±1 such that σ·b is on a's side: the relative pose ā(σb) is its own canonical_sign, so its
/// rotor has a positive scalar part ⟨qa_a, σ qa_b⟩ (the relative rotation is through less than a
/// half turn; exactly a half turn: the canonical tie rule). The same for a ↦ −a or b ↦ −b.
double aligned_sign(const Pose<double>& a, const Pose<double>& b);

/// The energy of the motion a method builds from a problem with these signs; may throw (the
/// pattern is then skipped).
using SignEnergy = std::function<double(const MotionProblem&)>;

/// What a rule chose.
struct SignChoice {
  MotionProblem problem;  ///< the problem with the chosen signs
  /// Per interval k (poses k, k+1): +1 when the chosen relative sign is the continuous one, −1 when
  /// the interval turns the long way round (relative rotor with a negative scalar part).
  std::vector<int> interval_signs;
  std::size_t constructions = 0;  ///< how many times the energy was evaluated
};

/// The problem's poses with the signs of `rule` (file comment); `energy` is used by least_energy
/// only (and may be empty for the others).
SignChoice choose_signs(const MotionProblem& problem, PoseSignRule rule, const SignEnergy& energy);

}  // namespace g4motion::fitting
