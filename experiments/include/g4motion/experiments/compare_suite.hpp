// The seeded suite of comparison problems, and its shards. Problem i of seed S is drawn from its
// own std::mt19937_64 seeded with splitmix64(S ⊕ splitmix64(i)), so it does not depend on the
// other problems (shards draw only their own). Uniform numbers are made from the engine's 64-bit
// outputs by this code (u = (bits >> 11)·2⁻⁵³, integers by bits mod k), not by
// std::*_distribution (implementation-defined), one draw per statement, so a seed gives the same
// numbers on every platform (the poses made from them go through std::sin, cos, pow and sqrt,
// whose last bit may differ). A random unit vector is (√(1 − z²) cos φ, √(1 − z²) sin φ, z),
// z ~ U(−1, 1), φ ~ U(0, 2π). Each problem:
//   • N ~ {2, 3, 4, 5} poses at t_0 = 0, t_{k+1} = t_k + U(0.5, 1.5);
//   • the body: a box with sides U(0.5, 2), mass U(0.5, 2), centred at the reference point (the
//     body origin); its size L = the longest side;
//   • translations: s = L·10^U(−1, 1.5); p_0 = 0, p_{k+1} = p_k + s·U(0.5, 1.5)·(unit vector);
//   • rotations: R_0 through U(0, π) about a random axis, R_{k+1} = R_k·(rotation through U(0, 2)
//     rad about a random axis) (the chords of fitting/problem.hpp are well defined); the pose is
//     S_k = R_k·T(p_k), cos(γ/2) > 0 for each factor;
//   • velocity pairs at both ends, and at every interior pose with probability ½ (one draw per
//     problem with N ≥ 3); v = (|p_N − p_0| / (t_N − t_0))·U(0.5, 1.5)·(unit vector),
//     Ω = U(0, 0.9)·B·(unit vector), B = 2n/(t_N − t_0) the bound of Theorem 5.1 for the counted
//     Bézier degree n = (N − 1) + (number of velocity pairs).
// Shard K/M (1 ≤ K ≤ M, K 1-based) holds the problems i with i mod M = K − 1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "g4motion/fitting/compare_problem.hpp"

namespace g4motion::experiments {

/// Problem `index` of the suite of `seed` (file comment), named by its index.
fitting::CompareProblem draw_problem(std::uint64_t seed, std::size_t index);

/// 1-based K of M: the problems i with i mod M = K − 1.
struct Shard {
  int k = 1, m = 1;
  bool holds(std::size_t index) const {
    return index % static_cast<std::size_t>(m) == static_cast<std::size_t>(k - 1);
  }
};
/// "K/M" with 1 ≤ K ≤ M (decimal integers); std::invalid_argument otherwise.
Shard parse_shard(const std::string& text);

/// The problems 0 … n − 1 of the seed's suite that the shard holds, in index order.
std::vector<fitting::CompareProblem> draw_suite(std::size_t n, std::uint64_t seed,
                                                Shard shard = {});

}  // namespace g4motion::experiments
