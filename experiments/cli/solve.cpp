// g4motion solve SPEC.json [-o MOTION.json]: a motion from pose and velocity constraints
// (issue 4; Mullineux, Cripps & Cross 2018, Theorem 5.1 and Section 6). The spec format is in
// spec_file.hpp, the output format in motion_file.hpp (what `g4motion sample` reads).
//
// Exit status: 0 success; 1 I/O error; 2 invalid input (message names the field by JSON
// pointer); 3 constraints that cannot be met as asked (the message says what would work).
// Nothing is written on failure; with -o the file is written whole (temporary + rename).
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>

#include "commands.hpp"
#include "motion_file.hpp"
#include "spec_file.hpp"

namespace g4motion::cli {

namespace {

constexpr const char* kSolveUsage =
    "usage: g4motion solve SPEC.json [-o MOTION.json]\n"
    "  Build a Bezier or clamped B-spline motion through the poses of SPEC.json meeting its\n"
    "  velocity constraints (Theorem 5.1 at the ends). SPEC '-' reads standard input.\n"
    "  Without -o the motion file goes to standard output.\n"
    "exit status: 0 ok, 1 I/O error, 2 invalid input, 3 constraints cannot be met as asked\n";

bool all_finite(const MotionFile& m) {
  for (const auto& p : m.control_poses)
    if (!p.is_finite()) return false;
  for (double k : m.knots)
    if (!std::isfinite(k)) return false;
  return std::isfinite(m.t0) && std::isfinite(m.t1);
}

// The JSON pointer of a constraint's field for an error from the fitting layer.
std::string pointer_of(const fitting::ConstraintError& e, const char* field) {
  if (!e.index()) return "/poses";
  return "/poses/" + std::to_string(*e.index()) + (field[0] ? std::string("/") + field : "");
}

}  // namespace

SolveError::SolveError(int status, std::string pointer, const std::string& message)
    : std::runtime_error(pointer + ": " + message),
      status_(status),
      pointer_(std::move(pointer)),
      message_(message) {}

MotionFile solve(const SolveSpec& spec) {
  MotionFile file;
  try {
    if (spec.motion == "bezier") {
      fitting::BezierOptions opt;
      opt.degree = spec.degree;
      opt.reference_point = spec.reference_point;
      if (!spec.degree && fitting::minimal_bezier_degree(spec.poses, opt) > kMaxDegree) {
        throw SolveError(3, "/poses",
                         "the constraints need a Bezier motion of degree " +
                             std::to_string(fitting::minimal_bezier_degree(spec.poses, opt)) +
                             ", above the maximum " + std::to_string(kMaxDegree) +
                             "; use \"motion\": \"bspline\" (or fewer constraints / a longer "
                             "parameter domain)");
      }
      file = make_motion_file(fitting::interpolate_bezier(spec.poses, opt), spec.reference_point);
    } else {
      fitting::BSplineOptions opt;
      opt.degree = spec.degree;
      opt.reference_point = spec.reference_point;
      file = make_motion_file(fitting::interpolate_bspline(spec.poses, opt), spec.reference_point);
    }
  } catch (const fitting::ConstraintError& e) {
    using K = fitting::ConstraintError::Kind;
    switch (e.kind()) {
      case K::invalid:
        throw SolveError(2, pointer_of(e, ""), e.what());
      case K::degree_too_small:
        throw SolveError(2, "/degree", e.what());
      case K::infeasible:
        throw SolveError(3, pointer_of(e, "angular_velocity"), e.what());
      case K::unsupported:
        throw SolveError(spec.motion == "bspline" && e.index() &&
                                 (*e.index() == 0 || *e.index() + 1 == spec.poses.size())
                             ? 2
                             : 3,
                         pointer_of(e, "velocity"), e.what());
      case K::singular:
        throw SolveError(3, "/poses",
                         std::string(e.what()) + "; try another degree or move the interior parameters");
    }
    throw SolveError(3, "/poses", e.what());
  } catch (const std::invalid_argument& e) {
    throw SolveError(2, "/poses", e.what());
  } catch (const std::domain_error& e) {
    throw SolveError(3, "/poses", e.what());
  }
  if (!all_finite(file)) {
    throw SolveError(3, "/poses",
                     "the solution overflows double precision (inputs too large, or |Omega| too close "
                     "to 2n/(t1 - t0)); scale the inputs or raise the degree");
  }
  for (auto& pose : file.control_poses)
    for (auto& x : pose.coefficients()) x += 0.0;  // write -0 as 0
  return file;
}

int run_solve(const Args& args, std::ostream& out, std::ostream& err) {
  std::string spec_path, out_path;
  bool have_out = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      out << kSolveUsage;
      return 0;
    }
    if (a == "-o" || a == "--output") {
      if (i + 1 >= args.size() || have_out) {
        err << "g4motion solve: " << a << " needs one file name\n" << kSolveUsage;
        return 2;
      }
      out_path = args[++i];
      have_out = true;
      if (out_path.empty()) {
        err << "g4motion solve: empty output file name\n";
        return 2;
      }
      continue;
    }
    if (a.size() > 1 && a[0] == '-') {
      err << "g4motion solve: unknown option '" << a << "'\n" << kSolveUsage;
      return 2;
    }
    if (!spec_path.empty()) {
      err << "g4motion solve: more than one spec file\n" << kSolveUsage;
      return 2;
    }
    spec_path = a;
  }
  if (spec_path.empty()) {
    err << "g4motion solve: missing SPEC.json\n" << kSolveUsage;
    return 2;
  }

  std::string text;
  if (spec_path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(spec_path, std::ios::binary);
    if (!in) {
      err << "g4motion solve: cannot read '" << spec_path << "'\n";
      return 1;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) {
      err << "g4motion solve: error reading '" << spec_path << "'\n";
      return 1;
    }
    text = ss.str();
  }

  SolveSpec spec;
  try {
    spec = parse_spec(parse_spec_text(text));
  } catch (const SpecError& e) {
    err << "g4motion solve: " << spec_path << ": " << e.what() << '\n';
    return 2;
  }

  MotionFile file;
  try {
    file = solve(spec);
  } catch (const SolveError& e) {
    err << "g4motion solve: " << spec_path << ": " << e.what() << '\n';
    return e.status();
  }
  const std::string content = to_json(file).dump(2) + "\n";
  if (!have_out || out_path == "-") {
    out << content;
    out.flush();
    if (!out) {
      err << "g4motion solve: cannot write standard output\n";
      return 1;
    }
    return 0;
  }
  try {
    write_text_file_atomically(out_path, content);
  } catch (const MotionFileIoError& e) {
    err << "g4motion solve: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace g4motion::cli
