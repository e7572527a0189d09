// g4motion reproduce [--examples FILE] [--out DIR] [--figures] [--script FILE]: the reproduction
// package of Mullineux, Cripps & Cross (2018), Section 6 — the experiments library's
// reproduce_examples_file (g4motion/experiments/reproduction.hpp) written by
// write_reproduction_package: DIR/results.json, DIR/report.md and, with --figures, the
// DIR/figures/*.png of scripts/figures.py (/usr/bin/python3, matplotlib).
//
// Exit status: 0 success; 1 I/O error (or Python/matplotlib missing with --figures); 2 invalid
// input (the message names the field by JSON pointer). Everything is written to a staging
// directory inside DIR first and renamed into place only when all of it succeeded.
#include <exception>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

#include "command.hpp"
#include "commands.hpp"
#include "g4motion/experiments/reproduction.hpp"
#include "g4motion/io/errors.hpp"

namespace g4motion::cli {

namespace {

constexpr const char* kReproduceUsage =
    R"(usage: g4motion reproduce [--examples FILE] [--out DIR] [--figures] [--script FILE]
  Solve the examples of Mullineux, Cripps & Cross (2018) with `g4motion solve` and write
  DIR/results.json and DIR/report.md (printed vs computed control poses, derived properties
  exactly and by finite differences with h = 0.001, slerp and matrix-method baselines,
  and every method of `g4motion compare` with its metrics and energy ratios to the optimum).
  --examples  default papers/mullineux2018/examples.json (relative to the current directory)
  --out       default papers/mullineux2018
  --figures   also run /usr/bin/python3 scripts/figures.py (matplotlib) for DIR/figures/*.png
  --script    the figures script (default scripts/figures.py of $G4MOTION_SOURCE_DIR, of the
              installation (share/g4motion) or of the source tree g4motion was built from)
exit status: 0 ok, 1 I/O error (or Python/matplotlib missing), 2 invalid input
)";

}  // namespace

int run_reproduce(const Args& args, std::ostream& out, std::ostream& err) {
  Command cmd("reproduce", kReproduceUsage);
  std::string examples_path = "papers/mullineux2018/examples.json";
  std::string out_dir = "papers/mullineux2018";
  std::string script;
  bool figures = false;
  cmd.app()
      .add_option("--examples", examples_path)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd.app().add_option("--out", out_dir)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd.app().add_option("--script", script)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd.app().add_flag("--figures", figures);
  if (const std::optional<int> status = cmd.parse_options_only(args, out, err)) return *status;
  for (const auto& [option, value] :
       {std::pair{"--examples", &examples_path}, std::pair{"--out", &out_dir}})
    if (value->empty()) return cmd.usage_error(std::string(option) + " needs a value", err);
  if (cmd.app().count("--script") > 0 && script.empty())
    return cmd.usage_error("--script needs a value", err);
  if (script.empty()) script = experiments::default_figures_script();

  experiments::ReproductionResult package;
  try {
    package = experiments::reproduce_examples_file(examples_path);
  } catch (const io::InputError& e) {
    return cmd.fail(e, err, examples_path);
  } catch (const io::IoError& e) {
    return cmd.fail(e, err);
  } catch (const std::exception& e) {
    cmd.fail(e, err, examples_path);
    return static_cast<int>(io::ExitStatus::invalid_input);  // an unexpected error in the document
  }

  experiments::WrittenPackage written;
  try {
    written = experiments::write_reproduction_package(
        package, out_dir, figures ? std::optional<std::string>(script) : std::nullopt);
  } catch (const std::exception& e) {
    cmd.fail(e, err);
    return static_cast<int>(io::ExitStatus::io_error);
  }
  out << "g4motion reproduce: wrote " << written.results_path << ", " << written.report_path;
  if (!written.figures.empty())
    out << " and " << written.figures.size() << " figures in " << written.figures_dir;
  out << '\n';
  return 0;
}

}  // namespace g4motion::cli
