// The reproduction of Mullineux, Cripps & Cross (2018), Section 6, as library functions (what
// `g4motion reproduce` calls). Each example of the examples document
// (papers/mullineux2018/examples.json) is solved exactly as `g4motion solve` solves a spec
// (io::parse_spec and app::solve on the example's solve keys), then compared with what the paper
// prints: control poses, the derived properties at t0 and t1 computed exactly (kinematics()) and by
// the Section 6 finite-difference procedure (fd_rates_section6, h = 0.001, three schemes), and two
// baselines on the same control poses, the slerp motion (SlerpMotion) and the matrix-space blend
// (MatrixBlendMotion). Nothing prints; every failure is an io::Error (invalid input: io::InputError
// naming the field of the examples document by JSON pointer).
//
// The examples document: {"paper": .., "examples": {NAME: EXAMPLE, ...}, and optionally
// "errata_fd_note": TEMPLATE, "report_notes": [TEMPLATE, ...]} (report.hpp). An EXAMPLE is a solve
// spec (io/spec.hpp; "motion" is "bezier") whose poses carry velocity constraints at both ends,
// plus keys the solve ignores:
//   "source"                 where the example comes from (echoed into results.json);
//   "printed_control_poses"  the control poses the paper prints (arrays of 8 numbers), or null;
//   "printed_table"          the paper's derived properties {"t0": {r, a, gamma, v, Omega}, "t1"}
//                            or null (gamma in the example's angle_unit, like its poses' angles;
//                            results.json keeps radians and records "angle_unit");
//   "variants"               extra solves compared with the printed control poses:
//                            [{"name": N, "pose": k, FIELD: VALUE, ...}] — the spec with pose k's
//                            FIELDs (position, axis, angle, velocity, angular_velocity) replaced;
//                            results.json gets notes/N = {FIELD: VALUE, ...,
//                            "worst_control_pose_difference": ..};
//   "errata_fd_deviations"   the worst finite-difference deviations conventions.md reports for the
//                            example, {"forward_backward": x, "three_point": x, "central": x}
//                            (any of them), which the report compares with the measured ones.
// No example is treated specially by its name, except by the one extension of the report beyond
// the paper (zero_end_acceleration_extension below), which is about the paper's example 1 and is
// left out for a document without an example of that name.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "g4motion/io/json.hpp"

namespace g4motion::experiments {

/// The finite-difference step of Section 6.
inline constexpr double kReproductionStep = 0.001;

/// The reproduction package: the content of results.json and of report.md.
struct ReproductionResult {
  io::Json results;
  std::string report;
};

/// Reproduces every example of `examples_doc` (the parsed examples file; `examples_path` is only
/// named in the output) and writes the report. results.json's "extensions" holds what goes
/// beyond the paper: zero_end_acceleration_extension() of kZeroEndAccelerationExample when the
/// document has that example (empty otherwise). Throws io::InputError for an invalid document
/// (pointer into it) or a non-finite computed value.
ReproductionResult reproduce_examples(const io::Json& examples_doc,
                                      const std::string& examples_path);

/// Reads, parses (io::parse_spec_text) and reproduces the examples file at `path`: io::IoError if
/// it cannot be read, io::InputError otherwise.
ReproductionResult reproduce_examples_file(const std::string& path);

/// One example (the object at `pointer` of the examples document, e.g. "/examples/example1"):
/// its entry of results.json.
io::Json reproduce_example(const io::Json& example, const std::string& pointer);

/// The solve spec an example is made of: its solve keys only ("motion": "bezier" added; the keys
/// listed in the file comment left out).
io::Json example_solve_spec(const io::Json& example);

// ---- the extension beyond the paper: example 1 with zero end accelerations ---------------------

/// The example the extension solves again (the paper's example 1).
inline constexpr const char* kZeroEndAccelerationExample = "example1";
/// The key of the extension below results.json's "extensions".
inline constexpr const char* kZeroEndAccelerationKey = "zero_end_accelerations";
/// The figure scripts/figures.py draws for it (in the package's figures/).
inline constexpr const char* kZeroEndAccelerationFigure = "example1_accelerations.png";

/// Not a reproduction: the example (an EXAMPLE of the examples document, at `pointer`) solved
/// again with zero end accelerations — acceleration a = 0 and angular acceleration α = dΩ/dt = 0
/// (fitting::TwistRate) added at its first and last pose, every other constraint the same, and the
/// degree left to the default (fitting::minimal_bezier_degree, which counts the accelerations) —
/// beside the example's own motion (its solve spec as given). The end accelerations of a Bézier
/// motion are set by its first three and last three control poses; the paper's construction
/// (Theorem 5.1) fixes two at each end, and the third here comes from the closed form past it
/// (fitting/end_construction.hpp, papers/mullineux2018/acceleration.md). Returns the entry
/// results.json's "extensions"/kZeroEndAccelerationKey holds (where reproduce_examples adds
/// "example", the example's name):
///   "figure" (kZeroEndAccelerationFigure), "added_constraints";
///   "t": kPathPlotSamples equally spaced parameters of the domain;
///   "original", "zero_end_accelerations": each {"degree", "control_poses",
///     "end_accelerations" {"t0"/"t1": {"acceleration", "angular_acceleration"}} (exact
///     kinematics, motion/kinematics.hpp), "end_slopes" {"t0"/"t1": {"speed": d|v|/dt = v·a/|v|,
///     "angular_speed": d|Ω|/dt = Ω·α/|Ω|}} (null at a zero speed), "speed" and "angular_speed"
///     (|v(t)| of the reference point and |Ω(t)| at "t"), "peak_speed" and "peak_angular_speed"
///     ({"t", "value"}, motion/metrics.hpp's refined maxima), "residuals" (the worst miss of each
///     kind of constraint of the solve: "position", "rotation_rad", "velocity",
///     "angular_velocity" and, where constrained, "acceleration", "angular_acceleration", all
///     Euclidean norms), "energy_acc" (the covariant-acceleration energy for the example's
///     body), "path_length"};
///   "worst_end_acceleration": {"original", "zero_end_accelerations"}, each {"acceleration",
///     "angular_acceleration"}: the largest |a| and |α| at the two ends.
/// Throws io::InputError (pointer into the example) if it cannot be solved.
io::Json zero_end_acceleration_extension(const io::Json& example, const std::string& pointer);

/// The text of results.json (indent 1, a final newline).
std::string results_text(const io::Json& results);

// ---- the package on disk --------------------------------------------------------------------

/// The path of scripts/NAME (a figures script) from any working directory:
/// $G4MOTION_SOURCE_DIR/scripts/NAME when that variable is set; otherwise the first that exists of
/// the installed copy beside the executable (<prefix>/share/g4motion/scripts/NAME for
/// <prefix>/bin/g4motion), the source tree the library was built from, and ./scripts/NAME (which is
/// also what is returned when none exists, so that the error names it).
std::string find_script(const std::string& name);

/// find_script("figures.py").
std::string default_figures_script();

/// io::IoError ("...; nothing written") unless /usr/bin/python3 with matplotlib and `script` exist.
void check_figures_prerequisites(const std::string& script);

/// Runs `/usr/bin/python3 SCRIPT RESULTS_JSON FIGURES_DIR`; io::IoError if it fails or did not
/// write FIGURES_DIR/NAME.png for every example NAME of `results` and the "figure" of every entry
/// of its "extensions". Returns the file names.
std::vector<std::string> run_figures_script(const std::string& script,
                                            const std::string& results_json,
                                            const std::string& figures_dir,
                                            const io::Json& results);

/// What write_reproduction_package wrote.
struct WrittenPackage {
  std::string results_path, report_path, figures_dir;
  std::vector<std::string> figures;  ///< file names in figures_dir
};

/// Writes DIR/results.json, DIR/report.md and, with a figures script, DIR/figures/NAME.png, all or
/// nothing (io::StagedDirectory: staged inside DIR, renamed into place when all of it succeeded;
/// a DIR that did not exist is removed again on failure). The figures prerequisites are checked
/// before anything is written. Throws io::IoError.
WrittenPackage write_reproduction_package(const ReproductionResult& package, const std::string& dir,
                                          const std::optional<std::string>& figures_script);

}  // namespace g4motion::experiments
