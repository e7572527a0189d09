// The report of the reproduction (report.md) and the small template language its notes are
// written in. The prose that belongs to particular examples — what the paper does not print, what
// had to be inferred — is data of the examples document, not code:
//   "errata_fd_note": TEMPLATE   the report's quotation of the finite-difference figures conventions.md
//                                reports (after the table of measured deviations);
//   "report_notes": [TEMPLATE]   the further paragraphs of "What does not reproduce", numbered
//                                2, 3, ... in this order.
// A TEMPLATE is markdown in which "{POINTER}" or "{POINTER:SPEC}" stands for the value of
// results.json at the JSON pointer POINTER (which starts with '/' and holds no ':' or '}'),
// formatted by the fmt format specification SPEC (numbers; e.g. ".6f", ".2e", "g"; without SPEC a
// number is formatted as "{}" and a string is inserted as it is). "{{" and "}}" are literal braces.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "g4motion/io/json.hpp"

namespace g4motion::experiments {

/// `text` with every placeholder replaced by its value in `values`. Throws
/// io::InputError(`pointer`, ...) for a malformed placeholder, a pointer `values` does not have, a
/// value that is not a number or string, or a SPEC fmt rejects.
std::string substitute_placeholders(const std::string& text, const io::Json& values,
                                    const std::string& pointer);

/// The report's data from the examples document, validated (io::InputError naming the pointer).
struct ReportData {
  std::optional<std::string> errata_fd_note;
  std::vector<std::string> notes;
  /// example name → scheme (forward_backward, three_point, central) → conventions.md's figure.
  std::map<std::string, std::map<std::string, double>> errata_fd_deviations;
};
ReportData read_report_data(const io::Json& examples_doc);

/// The finite-difference figures of one example ("errata_fd_deviations" of the example at
/// `pointer`; empty when absent), validated: positive finite numbers, known schemes only.
std::map<std::string, double> read_errata_fd_deviations(const io::Json& example,
                                                        const std::string& pointer);

/// report.md from results.json's content and the report data; the notes' placeholders are
/// resolved in `results` (io::InputError at "/report_notes/i" or "/errata_fd_note").
std::string reproduction_report(const io::Json& results, const ReportData& data,
                                const std::string& examples_path);

}  // namespace g4motion::experiments
