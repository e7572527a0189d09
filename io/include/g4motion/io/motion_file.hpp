// The motion file: a JSON description of a Bézier, B-spline or slerp motion — what `g4motion solve`
// writes and `g4motion sample` reads.
//   {"motion": "bezier" | "bspline" | "slerp", "degree": n, "control_poses": [[8 numbers], ...],
//    "knots": [...] (bspline only), "domain": [t0, t1] (optional, default [0, 1]),
//    "reference_point": [x, y, z] (optional, default origin)}
// Pose coefficients in the paper's order 1, εe01, εe02, εe03, e12, e13, e23, εω. A Bézier or slerp
// motion of degree n has n + 1 poses; a B-spline m ≥ n + 1 poses and m + n + 1 knots, and its
// domain is [knots[n], knots[m]] ("domain", if given, must equal it). The optional keys "comment"
// and "metadata" (any JSON) are accepted and ignored; every other key is an error.
#pragma once

#include <string>
#include <vector>

#include "g4motion/io/json.hpp"
#include "g4motion/motion/any_motion.hpp"
#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/slerp.hpp"

namespace g4motion::io {

struct MotionFile {
  std::string kind = "bezier";  ///< "bezier", "bspline" or "slerp"
  int degree = 0;
  std::vector<Pose<double>> control_poses;
  std::vector<double> knots;  ///< bspline only
  double t0 = 0.0, t1 = 1.0;  ///< the domain (for a bspline: knots[degree], knots[poses])
  Vector3<double> reference_point = Vector3<double>::Zero();
};

/// Validates and converts; throws InputError naming the field.
MotionFile parse_motion_file(const Json& j);
/// Parses JSON text as a motion file (a syntax error: InputError("", "not valid JSON: ...")).
MotionFile parse_motion_file_text(const std::string& text);
/// Reads and parses a file: IoError if unreadable, else as parse_motion_file_text.
MotionFile read_motion_file(const std::string& path);

Json to_json(const MotionFile& m);
inline void to_json(Json& j, const MotionFile& m) { j = to_json(m); }
/// The file's text as `g4motion solve` writes it (2-space indented JSON and a newline).
std::string motion_file_text(const MotionFile& m);
/// Writes the file whole (temporary file + rename); throws IoError.
void write_motion_file(const std::string& path, const MotionFile& m);

/// Motion files from motions.
MotionFile make_motion_file(const BezierMotion<double>& m,
                            const Vector3<double>& reference_point = Vector3<double>::Zero());
MotionFile make_motion_file(const BSplineMotion<double>& m,
                            const Vector3<double>& reference_point = Vector3<double>::Zero());
MotionFile make_motion_file(const SlerpMotion<double>& m,
                            const Vector3<double>& reference_point = Vector3<double>::Zero());

/// The motion a (parsed) file describes (holding a BezierMotion, BSplineMotion or SlerpMotion);
/// throws InputError.
AnyMotion make_motion(const MotionFile& m);

}  // namespace g4motion::io
