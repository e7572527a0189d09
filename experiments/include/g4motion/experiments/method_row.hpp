// One row of a comparison: one method's metrics on one problem (compare.hpp measures them), and
// its one serialisation — the numeric fields in column order (results.csv, Python) and the row
// as JSON (results.json of the reproduction).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "g4motion/io/json.hpp"

namespace g4motion::experiments {

/// Numbers of a failed row are unset (0 / nullopt) and never written.
struct MethodRow {
  std::string problem, method;
  bool ok = false;
  std::string reason;  ///< why it failed
  double residual_position = 0, residual_rotation = 0, residual_velocity = 0,
         residual_angular_velocity = 0;
  double energy_acc = 0;
  std::optional<double> energy_ratio;  ///< to the reference optimum (methods.hpp)
  double energy_swept = 0, max_speed = 0, max_angular_speed = 0, path_length = 0;
  double world_frame_defect = 0, body_frame_defect = 0;
  double construct_us = 0, eval_ns = 0;
  std::optional<double> path_deviation, energy_error;
  /// Of the reference optimum: the homotopy class of each interval, "short;long;…" (which way
  /// round each interval turns, fitting/optimal_motion.hpp); a column of results.csv.
  std::optional<std::string> homotopy_classes;
  bool meets_constraints = false;
};

/// The numeric columns of results.csv, in order (between "method" and "meets_constraints").
const std::vector<std::string>& numeric_columns();
/// The columns of results.csv: problem, method, the numeric columns, homotopy_classes,
/// meets_constraints, status, reason.
const std::vector<std::string>& results_columns();
/// The columns that measure time (they differ between runs).
bool is_timing_column(std::string_view column);

/// The numeric fields of a row in column order: (column, value), the value unset where the row
/// leaves it unset and for every field of a failed row.
std::vector<std::pair<std::string_view, std::optional<double>>> row_numbers(const MethodRow& row);
/// Sets the numeric field `column` (one of numeric_columns()); a plain field reads nullopt as 0.
/// std::invalid_argument for another name.
void set_row_number(MethodRow& row, std::string_view column, std::optional<double> value);

/// The row as a JSON object: "status" ("ok" or "failed"), for a failed row "reason" and nothing
/// else; for a succeeded one "meets_constraints" and every numeric field (null where unset),
/// the timing fields only with `timing`. Problem and method are not included (the caller's keys).
io::Json method_row_json(const MethodRow& row, bool timing);

}  // namespace g4motion::experiments
