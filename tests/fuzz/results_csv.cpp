// Fuzz target results_csv: text → experiments::parse_results_csv (the reader of a comparison's
// results.csv, used by `g4motion compare --merge`). Properties (a violation is a finding,
// fuzz_support.hpp):
//   • every failure is an io::InputError located "<name>:<line>";
//   • write → read round trip: rows = parse(text); parse(results_csv(rows)) gives rows again in
//     every field results_csv writes — problem, method and reason (with newlines and carriage
//     returns as spaces, as results_csv writes them), status; for an ok row every number
//     (equal as doubles, unset stays unset) and meets_constraints — and results_csv of that is
//     the same text (the writer is a fixed point after one pass). A failed row's numbers are not
//     written (its numbers are unset by definition), so they are not compared.
// Inputs above 16 KB are skipped.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "g4motion/experiments/compare_output.hpp"
#include "g4motion/io/errors.hpp"

namespace {

using namespace g4motion;
using g4motion::fuzz::finding;
using experiments::MethodRow;

std::string written(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

bool same_number(double a, double b) { return a == b; }
bool same_number(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || *a == *b);
}

void check_row(const MethodRow& a, const MethodRow& b, std::size_t i) {
  const std::string at = "row " + std::to_string(i) + ": ";
  if (written(a.problem) != b.problem || written(a.method) != b.method ||
      written(a.reason) != b.reason)
    finding(at + "the round trip changed a text field");
  if (a.ok != b.ok) finding(at + "the round trip changed the status");
  if (!a.ok) return;
  bool same =
      same_number(a.residual_position, b.residual_position) &&
      same_number(a.residual_rotation, b.residual_rotation) &&
      same_number(a.residual_velocity, b.residual_velocity) &&
      same_number(a.residual_angular_velocity, b.residual_angular_velocity) &&
      same_number(a.energy_acc, b.energy_acc) && same_number(a.energy_ratio, b.energy_ratio) &&
      same_number(a.energy_swept, b.energy_swept) && same_number(a.max_speed, b.max_speed) &&
      same_number(a.max_angular_speed, b.max_angular_speed) &&
      same_number(a.path_length, b.path_length) &&
      same_number(a.world_frame_defect, b.world_frame_defect) &&
      same_number(a.body_frame_defect, b.body_frame_defect) &&
      same_number(a.construct_us, b.construct_us) && same_number(a.eval_ns, b.eval_ns) &&
      same_number(a.path_deviation, b.path_deviation) &&
      same_number(a.energy_error, b.energy_error) && a.meets_constraints == b.meets_constraints;
  if (!same) finding(at + "the round trip changed a number or meets_constraints");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  std::vector<MethodRow> rows;
  try {
    rows = experiments::parse_results_csv(fuzz::text_of(data, size), "fuzz.csv");
  } catch (const io::InputError& e) {
    if (e.pointer().rfind("fuzz.csv:", 0) != 0)
      finding("an error not located at fuzz.csv:<line>: " + e.pointer());
    return 0;
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("parse_results_csv", e);
  }
  try {
    const std::string text = experiments::results_csv(rows);
    const std::vector<MethodRow> back = experiments::parse_results_csv(text, "written.csv");
    if (back.size() != rows.size())
      finding("the round trip changed the number of rows: " + std::to_string(rows.size()) + " -> " +
              std::to_string(back.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) check_row(rows[i], back[i], i);
    if (experiments::results_csv(back) != text)
      finding("results_csv is not a fixed point after one pass");
  } catch (const std::exception& e) {
    fuzz::unexpected_exception("results_csv round trip", e);
  }
  return 0;
}
