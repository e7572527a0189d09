// The solve spec (issue 4): the constraints `g4motion solve` turns into a motion.
//   {"motion": "bezier" | "bspline" (default "bezier"), "degree": n (optional),
//    "reference_point": [x, y, z] (optional, body coordinates, default origin),
//    "angle_unit": "rad" | "deg" (default "rad"),
//    "poses": [{"t": .., "position": [..], "axis": [..], "angle": ..,
//               "velocity": [..], "angular_velocity": [..]}, ...]}
// t strictly increasing (the first and last define the domain); velocity (of the reference
// point) and angular_velocity (world frame) are d/dt, optional, and come together; the axis is
// normalized (a zero axis is allowed only with a zero angle). Unknown keys are errors.
#pragma once

#include "json_field_error.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "g4motion/fitting/interpolation.hpp"

namespace g4motion::cli {

struct SolveSpec {
  std::string motion = "bezier";
  std::optional<int> degree;
  Vector3<double> reference_point = Vector3<double>::Zero();
  std::vector<fitting::PoseConstraint> poses;  ///< angles in radians, axes normalized
};

/// Invalid spec (exit status 2), located by JSON pointer.
class SpecError : public JsonFieldError {
 public:
  using JsonFieldError::JsonFieldError;
};

/// Parse JSON text (nesting deeper than 64 levels is refused); throws SpecError.
nlohmann::json parse_spec_text(const std::string& text);
/// Validate and convert; throws SpecError.
SolveSpec parse_spec(const nlohmann::json& j);

/// A spec that parses but cannot be solved as asked: status() is the exit status (2 invalid input,
/// 3 constraints that cannot be met), pointer() the JSON pointer of the field at fault.
class SolveError : public std::runtime_error {
 public:
  SolveError(int status, std::string pointer, const std::string& message);
  int status() const noexcept { return status_; }
  const std::string& pointer() const noexcept { return pointer_; }
  const std::string& message() const noexcept { return message_; }

 private:
  int status_;
  std::string pointer_;
  std::string message_;
};

struct MotionFile;
/// Solve a spec as `g4motion solve` does (Theorem 5.1 at the ends, interior poses by the
/// interpolation layer); the result has only finite numbers. Throws SolveError.
MotionFile solve(const SolveSpec& spec);

}  // namespace g4motion::cli
