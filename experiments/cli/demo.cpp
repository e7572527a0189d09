// `g4motion demo`: a short demonstration of the exact algebra G4 — Lemma 2.4 of Mullineux, Cripps
// & Cross (CAGD 2018) evaluated in exact arithmetic, each printed claim checked (the computation
// is the experiments library's, g4motion/experiments/demo.hpp). A failed check is reported and
// the exit status is 1.
#include "g4motion/experiments/demo.hpp"

#include <optional>
#include <ostream>
#include <string>

#include "command.hpp"
#include "commands.hpp"

namespace g4motion::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: g4motion demo
Print Lemma 2.4 (i) and (ii) of Mullineux, Cripps & Cross (CAGD 2018) evaluated exactly
(rational coefficients, Laurent series in eps) on a rational rotor and translators, with
the checks that each printed identity holds. Exit status 0 when every check passes.
)";

}  // namespace

int run_demo(const Args& args, std::ostream& out, std::ostream& err) {
  Command cmd("demo", kHelp);
  if (const std::optional<int> status = cmd.parse_options_only(args, out, err)) return *status;
  const experiments::DemoReport report = experiments::lemma_2_4_demo();
  for (const std::string& line : report.lines) out << line << '\n';
  return report.all_passed() ? 0 : 1;
}

}  // namespace g4motion::cli
