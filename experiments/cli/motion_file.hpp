// The motion file: a JSON description of a Bézier, B-spline or slerp motion (issue 3).
//   {"motion": "bezier" | "bspline" | "slerp", "degree": n, "control_poses": [[8 numbers], ...],
//    "knots": [...] (bspline only), "domain": [t0, t1] (optional, default [0, 1]),
//    "reference_point": [x, y, z] (optional, default origin)}
// Pose coefficients in the paper's order 1, εe01, εe02, εe03, e12, e13, e23, εω. A Bézier or slerp
// motion of degree n has n + 1 poses; a B-spline m ≥ n + 1 poses and m + n + 1 knots, and its
// domain is [knots[n], knots[m]] ("domain", if given, must equal it). The optional keys "comment"
// and "metadata" (any JSON) are accepted and ignored; every other key is an error.
#pragma once

#include "json_field_error.hpp"

#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "g4motion/motion/bezier.hpp"
#include "g4motion/motion/bspline.hpp"
#include "g4motion/motion/slerp.hpp"

namespace g4motion::cli {

struct MotionFile {
  std::string kind = "bezier";  ///< "bezier", "bspline" or "slerp"
  int degree = 0;
  std::vector<Pose<double>> control_poses;
  std::vector<double> knots;  ///< bspline only
  double t0 = 0.0, t1 = 1.0;  ///< the domain (for a bspline: knots[degree], knots[poses])
  Vector3<double> reference_point = Vector3<double>::Zero();
};

/// A malformed motion file (exit status 2), located by JSON pointer.
class MotionFileError : public JsonFieldError {
 public:
  using JsonFieldError::JsonFieldError;
};

/// The motion file could not be read or written (exit status 1, not 2).
class MotionFileIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Validate and convert; throws MotionFileError naming the field.
MotionFile parse_motion_file(const nlohmann::json& j);
/// Read and parse a file: MotionFileIoError if unreadable, MotionFileError (pointer "") for a
/// JSON syntax error, or as parse_motion_file.
MotionFile read_motion_file(const std::string& path);

nlohmann::json to_json(const MotionFile& m);
inline nlohmann::json motion_file_to_json(const MotionFile& m) { return to_json(m); }
inline void to_json(nlohmann::json& j, const MotionFile& m) { j = to_json(m); }
/// Write the file whole (temporary file + rename); throws MotionFileIoError.
void write_motion_file(const std::string& path, const MotionFile& m);
/// Write `content` to `path` through a temporary file in the same directory and a rename, so a
/// reader never sees a partial file; throws MotionFileIoError.
void write_text_file_atomically(const std::string& path, const std::string& content);

/// Motion files from motions.
MotionFile make_motion_file(const BezierMotion<double>& m,
                            const Vector3<double>& reference_point = Vector3<double>::Zero());
MotionFile make_motion_file(const BSplineMotion<double>& m,
                            const Vector3<double>& reference_point = Vector3<double>::Zero());
MotionFile make_motion_file(const SlerpMotion<double>& m,
                            const Vector3<double>& reference_point = Vector3<double>::Zero());

using AnyMotion = std::variant<BezierMotion<double>, BSplineMotion<double>, SlerpMotion<double>>;
/// The motion a (parsed) file describes; throws MotionFileError.
AnyMotion make_motion(const MotionFile& m);

}  // namespace g4motion::cli
