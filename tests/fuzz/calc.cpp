// Fuzz target calc: the input as a calc program (io/calc.hpp, the syntax in calc_parser.hpp) →
// io::evaluate_calc in CalcMode::exact and in CalcMode::floating. Properties (a violation is a
// finding, fuzz_support.hpp):
//   • every failure is a SourceError (CalcParseError / CalcEvalError) at an offset within the
//     program, and io::format_calc_error formats it;
//   • a successful float evaluation has only finite coefficients;
//   • JSON round trip: io::to_json(v) → text → io::calc_value_from_json gives the same known
//     terms (io::to_json of the two identical; for exact values the multivectors equal, every
//     coefficient the same rational; for doubles the shortest texts are equal, hence the same
//     doubles bit for bit), and truncation_notes names exactly the coefficients with an O() bound;
//   • print and read back (exact mode): the paper-style text of to_text uses ε, superscripts and
//     juxtaposition ("(2ε⁻¹ - 1/2) e0 + 3 e1"), which the calc grammar does not read (NAME is
//     ASCII, there is no implicit product), so it is re-read only when it parses (a plain
//     rational) — re-evaluating it must give the value. The value is also printed as a program
//     of the calc language itself — Σ (n/d)·eps^p·blade, with eps^-p written /eps^p and powers
//     above calc::kMaxExponent as (eps^4096)^q·eps^r — and re-evaluating that program gives the
//     same known terms (exactly the same value when v has no O() bound), unless that program is
//     longer than a program may be (io::limits::kMaxCalcProgramBytes).
// Inputs above 1 KB are skipped (a product may take up to about a second by the evaluator's
// own limits, calc::kMaxProductWork), and the printing round trips are skipped for an exact value
// with a coefficient of more than kMaxCheckedBits bits: decimal conversion of such numbers is
// quadratic, and under ASan + UBSan the round trips of one 80 000-bit coefficient take ~40 s
// (0.1 s in a Release build) — libFuzzer's timeout, not a bug; the code paths are the same for
// smaller numbers.
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "g4motion/algebra/blades.hpp"
#include "g4motion/io/calc.hpp"
#include "g4motion/io/calc_parser.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/calc_limits.hpp"

namespace {

using namespace g4motion;
using g4motion::fuzz::finding;
using io::CalcExact;
using io::CalcFloat;
namespace calc = io::calc;

// eps^k for k ≥ 0 in the calc language (the exponent limit is calc::kMaxExponent).
std::string eps_power(long long k) {
  const long long m = calc::kMaxExponent;
  std::string s;
  if (k / m > 0) s += "(eps^" + std::to_string(m) + ")^" + std::to_string(k / m);
  if (k % m > 0) s += std::string(s.empty() ? "" : "*") + "eps^" + std::to_string(k % m);
  return s.empty() ? "1" : s;
}

// The known terms of an exact value as a calc program: Σ (n/d)*eps^p*blade.
std::string as_program(const CalcExact& x) {
  std::string out;
  for (int m : kBladePrintOrder) {
    for (const auto& [p, c] : x[m].terms()) {
      // Appended piece by piece ("(" + s would trip GCC 12's -Wrestrict false positive at -O3).
      if (!out.empty()) out += " + ";
      out += '(';
      out += c.str();
      out += ')';
      if (p > 0) {
        out += '*';
        out += eps_power(p);
      }
      if (p < 0) {
        out += "/(";
        out += eps_power(-static_cast<long long>(p));
        out += ')';
      }
      if (m != 0) {
        out += '*';
        out += blade_name(m);
      }
    }
  }
  return out.empty() ? "0" : out;
}

constexpr std::size_t kMaxCheckedBits = 4096;

bool small_coefficients(const CalcExact& x) {
  using boost::multiprecision::denominator;
  using boost::multiprecision::msb;
  using boost::multiprecision::numerator;
  for (int m = 0; m < kBladeCount; ++m)
    for (const auto& [p, c] : x[m].terms()) {
      // Not auto: abs(numerator(c)) is an expression template.
      const boost::multiprecision::cpp_int n = abs(numerator(c));
      if ((n != 0 && msb(n) >= kMaxCheckedBits) || msb(denominator(c)) >= kMaxCheckedBits)
        return false;
    }
  return true;
}

bool all_exact(const CalcExact& x) {
  for (int m = 0; m < kBladeCount; ++m)
    if (!x[m].is_exact()) return false;
  return true;
}

template <class T>
std::size_t bounded_coefficients(const Multivector<T>& x) {
  std::size_t n = 0;
  for (int m = 0; m < kBladeCount; ++m) n += x[m].is_exact() ? 0 : 1;
  return n;
}

void check_value(const std::string& program, io::CalcMode mode, const io::CalcValue& v) {
  const char* name = mode == io::CalcMode::exact ? "exact" : "float";
  if (const auto* f = std::get_if<CalcFloat>(&v)) {
    for (int m = 0; m < kBladeCount; ++m)
      for (const auto& [p, c] : (*f)[m].terms())
        if (!std::isfinite(c))
          finding(std::string(name) + ": a non-finite coefficient of " + blade_name(m) +
                  " in a successful result");
  }
  if (const auto* e = std::get_if<CalcExact>(&v); e && !small_coefficients(*e)) return;
  // JSON round trip.
  const nlohmann::ordered_json j = io::to_json(v);
  const io::CalcValue back = io::calc_value_from_json(nlohmann::json::parse(j.dump()), mode);
  if (io::to_json(back) != j)
    finding(std::string(name) + ": to_json -> calc_value_from_json changed the value");
  const std::size_t notes = io::truncation_notes(v).size();
  const std::size_t bounded = std::visit([](const auto& x) { return bounded_coefficients(x); }, v);
  if (notes != bounded)
    finding(std::string(name) + ": truncation_notes does not match the O() bounds");
  const std::string text = io::to_text(v);
  if (text.empty()) finding(std::string(name) + ": empty to_text");
  const auto* x = std::get_if<CalcExact>(&v);
  if (!x) return;
  if (all_exact(*x) && !(std::get<CalcExact>(back) == *x))
    finding("exact: calc_value_from_json(to_json(v)) != v");
  // Print and read back, through to_text where the grammar reads it.
  bool parses = true;
  try {
    (void)calc::parse(text);
  } catch (const io::CalcParseError&) {
    parses = false;
  }
  if (parses && all_exact(*x)) {
    const io::CalcValue again = io::evaluate_calc(text, io::CalcMode::exact);
    if (!(std::get<CalcExact>(again) == *x))
      finding("exact: to_text read back is another value: " + text);
  }
  // ... and through the calc program of its known terms.
  const std::string printed = as_program(*x);
  if (printed.size() > io::limits::kMaxCalcProgramBytes) return;  // longer than a program may be
  const CalcExact reread = std::get<CalcExact>(io::evaluate_calc(printed, io::CalcMode::exact));
  if (io::to_json(io::CalcValue(reread)) != j)
    finding("exact: the printed program does not evaluate to the value: " + printed.substr(0, 400));
  if (all_exact(*x) && !(reread == *x)) finding("exact: the printed program gives another value");
  (void)program;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 1024) return 0;
  const std::string program = fuzz::text_of(data, size);
  for (const io::CalcMode mode : {io::CalcMode::exact, io::CalcMode::floating}) {
    const char* name = mode == io::CalcMode::exact ? "exact" : "float";
    std::optional<io::CalcValue> v;
    try {
      v.emplace(io::evaluate_calc(program, mode));
    } catch (const io::SourceError& e) {
      if (e.position() > program.size())
        finding(std::string(name) + ": error offset " + std::to_string(e.position()) +
                " beyond the program");
      try {
        const std::string message = io::format_calc_error(program, e);
        if (message.empty() || message.back() != '\n')
          finding("format_calc_error does not end in a newline");
      } catch (const std::exception& f) {
        fuzz::unexpected_exception("format_calc_error", f);
      }
      continue;
    } catch (const std::exception& e) {
      fuzz::unexpected_exception(name, e);
    }
    try {
      check_value(program, mode, *v);
    } catch (const std::exception& e) {
      fuzz::unexpected_exception(
          (std::string(name) + ": printing and reading back the value").c_str(), e);
    }
  }
  return 0;
}
