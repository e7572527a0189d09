// The calc language (`g4motion calc`) as library functions: evaluate a program of exact
// G4 expressions (Mullineux, Cripps & Cross 2018, Section 2: e0² = 1/ε, e1² = e2² = e3² = 1,
// coefficients Laurent series in ε) to a multivector, print it (paper-style text or JSON), read
// the JSON back, and format an error with a caret under the offending character. The syntax is in
// calc_parser.hpp. Nothing here prints.
//
// Names: eps; the blades e0 e1 e2 e3 e01 ... e0123 (ascending indices; indices in another order
// name the signed blade, e31 = −e13, e102 = −e012), w = e0123; variables
// assigned by `name = expr`. Functions: rev(x), grade(x, k), inner(x, y) = (xy+yx)/2,
// outer(x, y) = (xy-yx)/2, limit(x) (ε → 0), point(x, y, z) = e0 + x e1 + y e2 + z e3,
// translator(x, y, z) = 1 + ε e0 (x e1 + y e2 + z e3)/2, rotor(ax, ay, az, c, s) =
// c + s (ax e23 + ay e31 + az e12) (eq. (3): a unit rotor for a unit axis and c² + s² = 1),
// weight(P) = the e0 coefficient of a vector P (the paper's w(P), Section 2).
//
// Division by a scalar series that is not an exact monomial c·ε^k gives a series: each quotient
// coefficient is kept to kDivisionTerms powers of ε past its valuation and carries its O(ε^N)
// bound (shown by to_text; truncation_notes() names the coefficients concerned, for JSON, which
// has no field for it).
#pragma once

#include <boost/multiprecision/cpp_int.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "g4motion/algebra/multivector.hpp"
#include "g4motion/io/calc_parser.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/calc_limits.hpp"

namespace g4motion::io {

/// An expression that parses but cannot be evaluated ("cannot evaluate" in the messages of
/// `g4motion calc`), at the offset of the offending node. Malformed expressions throw
/// CalcParseError (calc_parser.hpp); both are SourceErrors.
class CalcEvalError : public SourceError {
 public:
  using SourceError::SourceError;
};

namespace calc {

/// A series divided by a non-monomial series keeps this many powers of ε past its valuation.
inline constexpr int kDivisionTerms = 8;
/// Largest exponent accepted by '^'.
inline constexpr std::int64_t kMaxExponent = 4096;
/// Resource limits that keep pathological input from hanging. The cost of a product is estimated
/// as (terms of a × limbs of its largest coefficient) × (the same for b), a limb being 64 bits of
/// numerator or denominator; it may not exceed kMaxProductWork (about a second of work). No
/// coefficient may grow beyond kMaxBits bits, and no power of ε beyond ±kMaxPower may appear.
inline constexpr std::int64_t kMaxProductWork = std::int64_t{1} << 22;
/// The products of one program together may not exceed this much work (about 8 products at the
/// limit: a few seconds).
inline constexpr std::int64_t kMaxProgramWork = 8 * kMaxProductWork;
inline constexpr std::int64_t kMaxBits = std::int64_t{1} << 18;
inline constexpr std::int64_t kMaxPower = std::int64_t{1} << 20;
/// A power x^k is refused at once if k times the span of powers of ε in x exceeds this.
inline constexpr std::int64_t kMaxPowerSpan = 1024;

}  // namespace calc

/// The coefficient field of an evaluation: exact rationals (the default) or doubles (--float).
enum class CalcMode { exact, floating };

using CalcExact = Multivector<boost::multiprecision::cpp_rational>;
using CalcFloat = Multivector<double>;
/// The value of a program: CalcExact in CalcMode::exact, CalcFloat in CalcMode::floating.
using CalcValue = std::variant<CalcExact, CalcFloat>;

/// Evaluates `program` (statements separated by ';'; the value of the last one) with
/// coefficients T = cpp_rational or double. Throws CalcParseError for a malformed program,
/// CalcEvalError for one that cannot be evaluated (unknown name, division by zero, a result
/// beyond the limits above, ...).
template <class T>
Multivector<T> evaluate_calc_as(std::string_view program);
extern template CalcExact evaluate_calc_as<boost::multiprecision::cpp_rational>(std::string_view);
extern template CalcFloat evaluate_calc_as<double>(std::string_view);

/// evaluate_calc_as in the given mode.
CalcValue evaluate_calc(std::string_view program, CalcMode mode = CalcMode::exact);

/// The paper-style text of a value, e.g. "(2ε⁻¹ - 1/2) e0 + 3 e1", "0"; truncated series end in
/// "+ O(ε^N)". No newline.
std::string to_text(const CalcValue& value);

/// {"<blade>": {"<ε exponent>": "<coefficient>", ...}, ...}: blades by grade, then
/// lexicographically ("1" for the scalar), exponents increasing; zero coefficients and blades are
/// left out (a zero value is {}). Exact coefficients are "n" or "n/d"; doubles the shortest text
/// that reads back as the same double. O(ε^N) bounds are not represented (see truncation_notes).
nlohmann::ordered_json to_json(const CalcValue& value);

/// One note per coefficient known only up to a bound, in the blade order of to_json:
/// "the e1 coefficient is known only up to O(ε⁸)".
std::vector<std::string> truncation_notes(const CalcValue& value);

/// Reads the output of to_json back (the inverse of to_json on values without O() bounds).
/// Throws InputError, located by a JSON pointer, for anything to_json does not write.
CalcValue calc_value_from_json(const nlohmann::json& j, CalcMode mode = CalcMode::exact);

/// The message for an error of evaluate_calc on `program`: "malformed expression: " (a
/// CalcParseError) or "cannot evaluate: " (any other SourceError), then calc::format_diagnostic —
/// the line and column, the source line and a caret under the offending character. Ends with a
/// newline.
std::string format_calc_error(std::string_view program, const SourceError& error);

}  // namespace g4motion::io
