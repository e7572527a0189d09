// Two Lie-group comparison methods, piecewise cubic through every pose of a
// MotionProblem (problem.hpp), meeting every pose, reference-point velocity and world angular
// velocity — the given ones, and at a pose without them the shared rule of problem.hpp
// (with_twists) — and C¹ at the breakpoints. One cubic per interval [t_k, t_{k+1}],
// h = t_{k+1} − t_k, from the end poses S_k, S_{k+1} (normalized) and their world twists W_k,
// W_{k+1} (S′ = S W; problem.hpp, end_construction.hpp's world_twist).
//
// screw_bezier — the de Casteljau construction on SE(3) with screw (geodesic) steps of Park &
// Ravani (1995), U exp(u log(U⁻¹V)): on unit even elements this is exactly the slerp tableau
// U(ŪV)^u of Mullineux, Cripps & Cross (2018, Section 3), so each segment is a SlerpMotion<double>
// (slerp.hpp) of degree 3 with control poses
//     P0 = S_k,  P1 = S_k exp(W_k h/3),  P2 = S_{k+1} exp(−W_{k+1} h/3),  P3 = S_{k+1}.
// Why: at u = 0 every level-r entry b_i^r of the tableau is P_i, and the u-derivative of
// b_0^r = b_0^{r−1}(b̄_0^{r−1} b_1^{r−1})^u at u = 0 is (b_0^{r−1})′ + P0 log(P̄0P1) (the exponent u
// kills the dependence of the power on its base), so by induction S_u(0) = n P0 log(P̄0P1); with
// u = (t − t_k)/h and n = 3, S′(t_k) = (3/h) P0 log(exp(W_k h/3)) = S_k W_k — the constraint.
// The far end is the mirror: U(ŪV)^u = V(V̄U)^{1−u}, so S′(t_{k+1}) = −(3/h) P3 log(P̄3P2) =
// S_{k+1} W_{k+1}. log(exp(X)) = X needs the half angle |Ω|h/6 of X below π:
// |Ω| < 6π/h at both ends of every interval (else ConstraintError::Kind::infeasible). Compare the
// G4 Bézier's |Ω| < 2n/h (Theorem 5.1).
//
// Signs (problem.hpp: a problem is rigid-body data). P1 is built from P0 and P2 from P3, so only
// the relative sign of the two halves is a choice: P2 and P3 are taken with the sign σ that puts
// P2 on P1's side (sign_rule.hpp's aligned_sign: the rotor of P̄1P2 has a non-negative scalar
// part), so the middle leg turns through less than a half turn — the principal logarithm of the
// 4×4 matrices, as the Lie-group de Casteljau on SE(3) takes it; the next segment starts from
// this P3, so the piecewise motion is one continuous curve of rotors (at t_k it is ±S_k). The end legs P̄0P1 = exp(W_k h/3)
// and P̄2P3 are fixed by the twists; where |Ω|h/3 < π they too are the principal logarithm, and
// the whole tableau is the matrix de Casteljau with principal logarithms at every leg wherever
// each of its legs turns through less than a half turn (tests/fitting/lie_reference_test.cpp).
// (Where |Ω|h/3 ≥ π the matrix construction cannot meet Ω at all; the rotor one still does.) The
// motion's transforms are then the same whichever sign each S_k is given with; the chord twists of
// the filling rule are the principal ones (problem.hpp).
//
// product_bezier — SO(3) × R³ (product_bezier.hpp): per interval a cubic ProductBezierMotion with
// the polynomial Bézier control points of the reference point's path
//     p0 = q_k,  p1 = q_k + v_k h/3,  p2 = q_{k+1} − v_{k+1} h/3,  p3 = q_{k+1}   (q = S̄rS),
// so p′(t_k) = 3(p1 − p0)/h = v_k, and the quaternion de Casteljau of the rotations with
//     R0 = R_k,  R1 = R_k exp((h/6) Ω_k·b),  R2 = R_{k+1} exp(−(h/6) Ω_{k+1}·b),  R3 = R_{k+1}
// (R the rotational part of S, b = (e23, e31, e12), so that (Ω/2)·b is the rotational part of the
// world twist W): as above R′(t_k) = R_k (Ω_k/2)·b, and pose.hpp's angular_velocity_world of
// R′ = R·((Ω/2)·b) is Ω. (In Hamilton quaternions q = conj(qa), x ↦ q x q*: q1 = exp(h Ω/6) q0,
// the world-frame angular velocity acting on the left.) Same bound |Ω| < 6π/h. The control poses
// handed to ProductBezierMotion are R_i·T(p_i − R_i r), which put r at p_i with rotation R_i.
// Signs as for screw_bezier: R2 and S_{k+1} take the sign that puts R2 on R1's side, so the middle
// rotation leg is the principal one (the SO(3) de Casteljau on 3×3 matrices).
//
// Both throw ConstraintError: invalid input (validate_constraints), infeasible |Ω| (index of the
// pose), singular where a leg of the tableau is a rotation through 2π (no unique screw).
#pragma once

#include "g4motion/fitting/interpolation.hpp"
#include "g4motion/fitting/problem.hpp"
#include "g4motion/motion/piecewise.hpp"
#include "g4motion/motion/product_bezier.hpp"
#include "g4motion/motion/slerp.hpp"

namespace g4motion::fitting {

/// The largest |Ω| a cubic segment of length h can meet in screw_bezier and product_bezier:
/// 6π/h (the half angle |Ω|h/6 of the end step below π).
double lie_cubic_max_angular_speed(double h);

/// The piecewise cubic screw (SE(3) de Casteljau) motion through the problem's poses (file
/// comment). Throws ConstraintError.
PiecewiseMotion<SlerpMotion<double>> screw_bezier(const MotionProblem& problem);

/// The piecewise cubic product (SO(3) × R³) motion through the problem's poses, following the
/// problem's reference point (file comment). Throws ConstraintError.
PiecewiseMotion<ProductBezierMotion<double>> product_bezier(const MotionProblem& problem);

}  // namespace g4motion::fitting
