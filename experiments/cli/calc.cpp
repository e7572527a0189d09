// `g4motion calc [--float] [--json] EXPR`: evaluates exact G4 expressions.
// The language — parser, evaluator, limits and printers — is g4motion::calc's
// (calc/, g4motion/io/calc.hpp); this command reads its options, calls it and prints.
#include "g4motion/io/calc.hpp"

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "command.hpp"
#include "commands.hpp"

namespace g4motion::cli {
namespace {

constexpr std::string_view kHelp =
    "usage: g4motion calc [--float] [--json] [--] EXPR\n"
    "Evaluate exact expressions in the geometric algebra G4 (e0^2 = 1/eps, e1^2 = e2^2 = e3^2 = "
    "1)\n"
    "whose coefficients are Laurent series in eps. Statements are separated by ';', 'name = expr'\n"
    "assigns, and the value of the last statement is printed.\n"
    "\n"
    "  literals   integers and decimals, read as exact rationals (0.1 is 1/10)\n"
    "  constants  eps, the blades e0 e1 e2 e3 e01 e02 e03 e12 e13 e23 e012 e013 e023 e123 e0123,\n"
    "             w (= e0123); indices in another order name the signed blade (e31 = -e13)\n"
    "  operators  + - * (geometric product), / (by a scalar or an invertible scalar series),\n"
    "             unary -, ^ (non-negative integer exponent, at most 4096; -e1^2 is -(e1^2)),\n"
    "             parentheses\n"
    "  functions  rev(x), grade(x, k), inner(x, y) = (xy+yx)/2, outer(x, y) = (xy-yx)/2,\n"
    "             limit(x) (eps -> 0), point(x, y, z) = e0 + x e1 + y e2 + z e3,\n"
    "             translator(x, y, z) = 1 + eps e0 (x e1 + y e2 + z e3)/2 (through (x, y, z)),\n"
    "             rotor(ax, ay, az, c, s) = c + s (ax e23 + ay e31 + az e12) (about the unit\n"
    "             axis a, c = cos(angle/2), s = sin(angle/2)), weight(P) = the e0 coefficient\n"
    "             of a vector P (the paper's w(P))\n"
    "Dividing by a series that is not a single term c eps^k keeps 8 powers of eps past the\n"
    "valuation of each quotient coefficient and prints the O(eps^N) bound.\n"
    "\n"
    "options:\n"
    "  --float    use double coefficients instead of exact rationals\n"
    "  --json     print {\"<blade>\": {\"<eps exponent>\": \"<coefficient>\", ...}, ...}\n"
    "             (the scalar blade is \"1\"; a zero result is {})\n"
    "  -h, --help print this help\n"
    "An EXPR starting with '-' is an expression, not an option (options start with '--').\n"
    "exit status: 0 success, 2 invalid options or a malformed or unevaluable expression\n"
    "example: g4motion calc 'T = translator(2, 0, 0); limit(rev(T) * point(1, 2, 3) * T)'\n";

}  // namespace

int run_calc(const Args& args, std::ostream& out, std::ostream& err) {
  Command cmd("calc", std::string(kHelp));
  bool use_float = false, json = false;
  cmd.app().add_flag("--float", use_float)->disable_flag_override();
  cmd.app().add_flag("--json", json)->disable_flag_override();
  // Everything else is kept, in order, for the checks below: an EXPR may start with '-' (-e1^2),
  // while an unknown '--word' before '--' is an error.
  cmd.app().allow_extras();
  if (const std::optional<int> status = cmd.parse(args, out, err)) return *status;
  std::vector<std::string> positional;
  bool options_done = false;
  for (const std::string& a : cmd.app().remaining()) {
    if (!options_done && a == "--") {
      options_done = true;
    } else if (!options_done && a.size() > 2 && a.starts_with("--")) {
      return cmd.usage_error("unknown option '" + a + "'", err);
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 1) {
    return cmd.usage_error("expected exactly one EXPR argument, got " +
                               std::to_string(positional.size()) + " (quote the expression)",
                           err);
  }
  const std::string& source = positional[0];
  try {
    const io::CalcValue value =
        io::evaluate_calc(source, use_float ? io::CalcMode::floating : io::CalcMode::exact);
    if (json) {
      out << io::to_json(value).dump() << '\n';
      for (const std::string& note : io::truncation_notes(value)) {
        err << "g4motion calc: note: " << note << '\n';
      }
    } else {
      out << io::to_text(value) << '\n';
    }
    return 0;
  } catch (const io::SourceError& e) {
    err << "g4motion calc: " << io::format_calc_error(source, e);
  } catch (const std::exception& e) {
    (void)cmd.fail(e, err, "cannot evaluate");
  }
  return static_cast<int>(io::ExitStatus::invalid_input);
}

}  // namespace g4motion::cli
