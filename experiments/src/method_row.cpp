// The row's fields and their one serialisation (method_row.hpp).
#include "g4motion/experiments/method_row.hpp"

#include <stdexcept>

namespace g4motion::experiments {

namespace {

// The numeric fields, in column order: a plain field is always set on a succeeded row.
struct NumericField {
  const char* name;
  double MethodRow::*plain;
  std::optional<double> MethodRow::*optional;
};

const std::vector<NumericField>& numeric_fields() {
  static const std::vector<NumericField> fields{
      {"residual_position", &MethodRow::residual_position, nullptr},
      {"residual_rotation", &MethodRow::residual_rotation, nullptr},
      {"residual_velocity", &MethodRow::residual_velocity, nullptr},
      {"residual_angular_velocity", &MethodRow::residual_angular_velocity, nullptr},
      {"energy_acc", &MethodRow::energy_acc, nullptr},
      {"energy_ratio", nullptr, &MethodRow::energy_ratio},
      {"energy_swept", &MethodRow::energy_swept, nullptr},
      {"max_speed", &MethodRow::max_speed, nullptr},
      {"max_angular_speed", &MethodRow::max_angular_speed, nullptr},
      {"path_length", &MethodRow::path_length, nullptr},
      {"world_frame_defect", &MethodRow::world_frame_defect, nullptr},
      {"body_frame_defect", &MethodRow::body_frame_defect, nullptr},
      {"construct_us", &MethodRow::construct_us, nullptr},
      {"eval_ns", &MethodRow::eval_ns, nullptr},
      {"path_deviation", nullptr, &MethodRow::path_deviation},
      {"energy_error", nullptr, &MethodRow::energy_error},
  };
  return fields;
}

}  // namespace

const std::vector<std::string>& numeric_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (const NumericField& f : numeric_fields()) c.emplace_back(f.name);
    return c;
  }();
  return columns;
}

const std::vector<std::string>& results_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c{"problem", "method"};
    c.insert(c.end(), numeric_columns().begin(), numeric_columns().end());
    c.insert(c.end(), {"homotopy_classes", "meets_constraints", "status", "reason"});
    return c;
  }();
  return columns;
}

bool is_timing_column(std::string_view column) {
  return column == "construct_us" || column == "eval_ns";
}

std::vector<std::pair<std::string_view, std::optional<double>>> row_numbers(const MethodRow& row) {
  std::vector<std::pair<std::string_view, std::optional<double>>> out;
  out.reserve(numeric_fields().size());
  for (const NumericField& f : numeric_fields()) {
    std::optional<double> v;
    if (row.ok) v = f.plain ? std::optional<double>(row.*f.plain) : row.*f.optional;
    out.emplace_back(f.name, v);
  }
  return out;
}

void set_row_number(MethodRow& row, std::string_view column, std::optional<double> value) {
  for (const NumericField& f : numeric_fields())
    if (column == f.name) {
      if (f.plain)
        row.*f.plain = value.value_or(0.0);
      else
        row.*f.optional = value;
      return;
    }
  throw std::invalid_argument("not a numeric column of results.csv: " + std::string(column));
}

io::Json method_row_json(const MethodRow& row, bool timing) {
  io::Json m = io::Json::object();
  m["status"] = row.ok ? "ok" : "failed";
  if (!row.ok) {
    m["reason"] = row.reason;
    return m;
  }
  m["meets_constraints"] = row.meets_constraints;
  for (const auto& [column, value] : row_numbers(row))
    if (timing || !is_timing_column(column))
      m[std::string(column)] = value ? io::Json(*value) : io::Json();
  return m;
}

}  // namespace g4motion::experiments
