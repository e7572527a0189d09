// g4motion solve SPEC.json [-o MOTION.json]: a motion from pose, velocity and acceleration
// constraints (Mullineux, Cripps & Cross 2018, Theorem 5.1 and Section 6; the accelerations past
// it, fitting/end_construction.hpp). The spec format is in
// io/spec.hpp, the output format in io/motion_file.hpp (what `g4motion sample` reads).
//
// Exit status: 0 success; 1 I/O error; 2 invalid input (message names the field by JSON
// pointer); 3 constraints that cannot be met as asked (the message says what would work).
// Nothing is written on failure; with -o the file is written whole (temporary + rename).
#include <iostream>
#include <optional>
#include <string>

#include "command.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/io/spec.hpp"

namespace g4motion::cli {

namespace {

constexpr const char* kSolveUsage =
    R"(usage: g4motion solve SPEC.json [-o MOTION.json]
  Build a Bezier or clamped B-spline motion through the poses of SPEC.json meeting its
  velocity and acceleration constraints (Theorem 5.1 at the ends). SPEC '-' reads standard input.
  Without -o the motion file goes to standard output.
exit status: 0 ok, 1 I/O error, 2 invalid input, 3 constraints cannot be met as asked
)";

}  // namespace

int run_solve(const Args& args, std::ostream& out, std::ostream& err) {
  Command cmd("solve", kSolveUsage);
  std::string spec_path;
  std::optional<std::string> out_path;
  cmd.app().add_option("SPEC.json", spec_path);
  cmd.app().add_option("-o,--output", out_path)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  if (const auto status = cmd.parse(args, out, err)) return *status;
  if (spec_path.empty()) return cmd.usage_error("missing SPEC.json", err);
  if (out_path && out_path->empty()) return cmd.usage_error("empty output file name", err);

  std::string content;
  try {
    const std::string text = spec_path == "-" ? io::read_stream(std::cin) : io::read_text_file(spec_path);
    try {
      content = io::motion_file_text(app::solve(io::parse_spec(io::parse_spec_text(text))));
    } catch (const io::InputError& e) {
      return cmd.fail(e, err, spec_path);
    }
    if (!out_path || *out_path == "-") {
      out << content;
      out.flush();
      if (!out) throw io::IoError("cannot write standard output");
    } else {
      io::write_file_atomically(*out_path, content);
    }
  } catch (const io::IoError& e) {
    return cmd.fail(e, err);
  }
  return 0;
}

}  // namespace g4motion::cli
