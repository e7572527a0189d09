// `g4motion calc [--float] [--json] EXPR`: evaluates exact G4 expressions (issue 2, "g4motion
// calc"). The syntax is in calc_parser.hpp; this file resolves names, evaluates on
// Multivector<T> (T = cpp_rational, or double under --float) and prints the result.
//
// Division by a scalar series that is not an exact monomial c·ε^k gives a series: each quotient
// coefficient is kept to kDivisionTerms powers of ε past its valuation and carries its O(ε^N)
// bound (printed in text output; under --json, which has no field for it, a note goes to stderr).
#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "calc_parser.hpp"
#include "commands.hpp"
#include "g4motion/algebra/laurent.hpp"
#include "g4motion/algebra/multivector.hpp"

namespace g4motion::cli {
namespace {

using boost::multiprecision::cpp_int;
using boost::multiprecision::cpp_rational;
using calc::Node;
using calc::NodeKind;

/// A series divided by a non-monomial series keeps this many powers of ε past its valuation.
constexpr int kDivisionTerms = 8;
/// Largest exponent accepted by '^'.
constexpr std::int64_t kMaxExponent = 4096;
/// Resource limits that keep pathological input from hanging. The cost of a product is estimated
/// as (terms of a × limbs of its largest coefficient) × (the same for b), a limb being 64 bits of
/// numerator or denominator; it may not exceed kMaxProductWork (about a second of work). No
/// coefficient may grow beyond kMaxBits bits, and no power of ε beyond ±kMaxPower may appear.
constexpr std::int64_t kMaxProductWork = std::int64_t{1} << 22;
constexpr std::int64_t kMaxBits = std::int64_t{1} << 18;
constexpr std::int64_t kMaxPower = std::int64_t{1} << 20;
/// A power x^k is refused at once if k times the span of powers of ε in x exceeds this.
constexpr std::int64_t kMaxPowerSpan = 1024;

constexpr std::string_view kHelp =
    "usage: g4motion calc [--float] [--json] [--] EXPR\n"
    "Evaluate exact expressions in the geometric algebra G4 (e0^2 = 1/eps, e1^2 = e2^2 = e3^2 = "
    "1)\n"
    "whose coefficients are Laurent series in eps. Statements are separated by ';', 'name = expr'\n"
    "assigns, and the value of the last statement is printed.\n"
    "\n"
    "  literals   integers and decimals, read as exact rationals (0.1 is 1/10)\n"
    "  constants  eps, the blades e0 e1 e2 e3 e01 e02 e03 e12 e13 e23 e012 e013 e023 e123 e0123,\n"
    "             w (= e0123)\n"
    "  operators  + - * (geometric product), / (by a scalar or an invertible scalar series),\n"
    "             unary -, ^ (non-negative integer exponent, at most 4096; -e1^2 is -(e1^2)),\n"
    "             parentheses\n"
    "  functions  rev(x), grade(x, k), inner(x, y) = (xy+yx)/2, outer(x, y) = (xy-yx)/2,\n"
    "             limit(x) (eps -> 0), point(x, y, z) = e0 + x e1 + y e2 + z e3,\n"
    "             translator(x, y, z) = 1 + eps e0 (x e1 + y e2 + z e3)/2 (through (x, y, z))\n"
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

/// An expression that parses but cannot be evaluated, at the offset of the offending node.
class EvalError : public calc::SourceError {
 public:
  using SourceError::SourceError;
};

// ---- coefficient helpers, per coefficient type ----------------------------------------------

template <class T>
T parse_literal(const std::string& text);

template <>
cpp_rational parse_literal<cpp_rational>(const std::string& text) {
  const std::size_t dot = text.find('.');
  if (dot == std::string::npos) return cpp_rational(cpp_int(text));
  const std::string digits = text.substr(0, dot) + text.substr(dot + 1);
  const std::size_t decimals = text.size() - dot - 1;
  cpp_int denominator = 1;
  for (std::size_t i = 0; i < decimals; ++i) denominator *= 10;
  return cpp_rational(cpp_int(digits), denominator);
}

template <>
double parse_literal<double>(const std::string& text) {
  double value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range) throw std::out_of_range("number out of range");
  (void)ptr;
  return value;
}

std::string coefficient_string(const cpp_rational& c) { return c.str(); }

std::string coefficient_string(double c) {
  // Shortest representation that reads back as the same double.
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, c);
  if (ec != std::errc()) return std::to_string(c);
  return std::string(buf, ptr);
}

std::int64_t coefficient_bits(const cpp_rational& c) {
  using boost::multiprecision::denominator;
  using boost::multiprecision::msb;
  using boost::multiprecision::numerator;
  const cpp_int n = abs(numerator(c));
  const cpp_int d = denominator(c);
  const std::int64_t bn = n == 0 ? 0 : static_cast<std::int64_t>(msb(n)) + 1;
  const std::int64_t bd = static_cast<std::int64_t>(msb(d)) + 1;
  return std::max(bn, bd);
}
std::int64_t coefficient_bits(double) { return 0; }

bool is_integral(const cpp_rational& c) { return boost::multiprecision::denominator(c) == 1; }
bool is_integral(double c) { return std::isfinite(c) && std::floor(c) == c; }

// The integer value of an exact coefficient, if it is one and |value| <= limit.
std::optional<std::int64_t> small_integer(const cpp_rational& c, std::int64_t limit) {
  using boost::multiprecision::denominator;
  using boost::multiprecision::numerator;
  if (denominator(c) != 1) return std::nullopt;
  const cpp_int n = numerator(c);
  if (n > limit || n < -limit) return std::nullopt;
  return static_cast<std::int64_t>(n);
}
std::optional<std::int64_t> small_integer(double c, std::int64_t limit) {
  if (!(c >= static_cast<double>(-limit) && c <= static_cast<double>(limit))) return std::nullopt;
  const auto i = static_cast<std::int64_t>(c);
  if (static_cast<double>(i) != c) return std::nullopt;
  return i;
}

// ---- blades -----------------------------------------------------------------------------------

// Blade masks in the order used for output: by grade, then lexicographically.
// (the same order as g4motion::kBladePrintOrder; spelled out here so the JSON order is fixed).
constexpr std::array<int, 16> kBladeOrder = {0b0000, 0b0001, 0b0010, 0b0100, 0b1000, 0b0011,
                                             0b0101, 0b1001, 0b0110, 0b1010, 0b1100, 0b0111,
                                             0b1011, 0b1101, 0b1110, 0b1111};

std::string blade_key(int mask) {
  if (mask == 0) return "1";
  std::string s = "e";
  for (int i = 0; i < 4; ++i) {
    if (mask & (1 << i)) s += static_cast<char>('0' + i);
  }
  return s;
}

// The mask of a blade name with strictly ascending indices in 0..3 (e0, e12, e0123, ...).
std::optional<int> blade_mask(std::string_view name) {
  if (name.size() < 2 || name.size() > 5 || name[0] != 'e') return std::nullopt;
  int mask = 0;
  int last = -1;
  for (std::size_t i = 1; i < name.size(); ++i) {
    const int d = name[i] - '0';
    if (d < 0 || d > 3 || d <= last) return std::nullopt;
    mask |= 1 << d;
    last = d;
  }
  return mask;
}

// For e31, e21, ...: the ascending name and the sign of the permutation, for a hint.
std::optional<std::string> blade_hint(std::string_view name) {
  if (name.size() < 3 || name.size() > 5 || name[0] != 'e') return std::nullopt;
  std::string digits(name.substr(1));
  for (char c : digits) {
    if (c < '0' || c > '3') return std::nullopt;
  }
  int inversions = 0;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    for (std::size_t j = i + 1; j < digits.size(); ++j) {
      if (digits[i] == digits[j]) return std::nullopt;
      if (digits[i] > digits[j]) ++inversions;
    }
  }
  std::sort(digits.begin(), digits.end());
  return std::string(name) + " = " + (inversions % 2 ? "-" : "") + "e" + digits;
}

constexpr std::array<std::string_view, 7> kFunctions = {"rev",   "grade",      "inner", "outer",
                                                        "limit", "translator", "point"};
bool is_function(std::string_view name) {
  return std::find(kFunctions.begin(), kFunctions.end(), name) != kFunctions.end();
}
bool is_constant(std::string_view name) {
  return name == "eps" || name == "w" || blade_mask(name).has_value();
}

// ---- the evaluator ------------------------------------------------------------------------------

template <class T>
class Evaluator {
 public:
  using L = Laurent<T>;
  using MV = Multivector<T>;

  MV run(const calc::Program& program) {
    MV value;
    for (const calc::Statement& s : program.statements) {
      value = eval(s.expr);
      if (s.target) {
        if (is_constant(*s.target) || is_function(*s.target)) {
          throw EvalError(s.target_pos, "cannot assign to the built-in name '" + *s.target + "'");
        }
        vars_[*s.target] = value;
      }
    }
    return value;
  }

 private:
  static MV from_scalar(const L& c) { return MV::scalar(c); }

  MV eval(const Node& n) {
    switch (n.kind) {
      case NodeKind::Number:
        return guarded(n.pos, [&] { return from_scalar(L(parse_literal<T>(n.text))); });
      case NodeKind::Name:
        return name(n);
      case NodeKind::Negate: {
        const MV x = eval(n.children[0]);
        return guarded(n.pos, [&] { return -x; });
      }
      case NodeKind::Sum: {
        MV acc = eval(n.children[0]);
        for (std::size_t k = 1; k < n.children.size(); ++k) {
          const MV x = eval(n.children[k]);
          acc = guarded(n.op_pos[k], [&] { return n.ops[k] == '+' ? acc + x : acc - x; });
        }
        return acc;
      }
      case NodeKind::Product: {
        MV acc = eval(n.children[0]);
        for (std::size_t k = 1; k < n.children.size(); ++k) {
          const MV x = eval(n.children[k]);
          acc = n.ops[k] == '*' ? multiply(acc, x, n.op_pos[k]) : divide(acc, x, n.op_pos[k]);
        }
        return acc;
      }
      case NodeKind::Power:
        return power(n);
      case NodeKind::Call:
        return call(n);
    }
    throw EvalError(n.pos, "internal error: unknown node");
  }

  // Runs f, turning an exception from the algebra into an evaluation error at `pos`.
  template <class F>
  static auto guarded(std::size_t pos, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const calc::SourceError&) {
      throw;
    } catch (const std::exception& e) {
      throw EvalError(pos, e.what());
    }
  }

  MV name(const Node& n) {
    if (n.text == "eps") return from_scalar(L::epsilon());
    if (n.text == "w") return MV::blade(0b1111, L(T(1)));
    if (const auto mask = blade_mask(n.text)) return MV::blade(*mask, L(T(1)));
    if (const auto it = vars_.find(n.text); it != vars_.end()) return it->second;
    if (is_function(n.text)) {
      throw EvalError(n.pos, "'" + n.text + "' is a function: call it as " + n.text + "(...)");
    }
    std::string message = "unknown name '" + n.text + "'";
    if (const auto hint = blade_hint(n.text)) {
      message += " (blades are written with ascending indices: " + *hint + ")";
    } else if (n.text == "epsilon" || n.text == "e") {
      message += " (eps is \xCE\xB5)";
    } else if (n.text == "omega") {
      message += " (w or e0123 is \xCF\x89)";
    }
    throw EvalError(n.pos, message);
  }

  // ---- size guards ----
  struct Size {
    std::int64_t terms = 0, bits = 0, power = 0;
  };
  static Size size_of(const MV& x) {
    Size s;
    for (int m = 0; m < kBladeCount; ++m) {
      const auto terms = x[m].terms();
      s.terms += static_cast<std::int64_t>(terms.size());
      for (const auto& [p, c] : terms) {
        s.bits = std::max(s.bits, coefficient_bits(c));
        s.power = std::max<std::int64_t>(s.power, p < 0 ? -static_cast<std::int64_t>(p) : p);
      }
    }
    return s;
  }
  // max power - min power of ε over all known terms of x (0 if there are none).
  static std::int64_t epsilon_span(const MV& x) {
    std::int64_t lo = 0, hi = 0;
    bool any = false;
    for (int m = 0; m < kBladeCount; ++m) {
      for (const auto& term : x[m].terms()) {
        const std::int64_t p = term.first;
        lo = any ? std::min(lo, p) : p;
        hi = any ? std::max(hi, p) : p;
        any = true;
      }
    }
    return hi - lo;
  }
  static void check_product_size(const MV& a, const MV& b, std::size_t pos) {
    const Size sa = size_of(a), sb = size_of(b);
    const std::int64_t work = (sa.terms * (1 + sa.bits / 64)) * (sb.terms * (1 + sb.bits / 64));
    if (work > kMaxProductWork || sa.bits + sb.bits > kMaxBits || sa.power + sb.power > kMaxPower) {
      throw EvalError(pos, "result too large to compute (the limits are about " +
                               std::to_string(kMaxProductWork) +
                               " coefficient-limb products "
                               "per product, " +
                               std::to_string(kMaxBits) +
                               "-bit coefficients and powers of \xCE\xB5 up to \xC2\xB1" +
                               std::to_string(kMaxPower) + ")");
    }
  }

  MV multiply(const MV& a, const MV& b, std::size_t pos) {
    check_product_size(a, b, pos);
    return guarded(pos, [&] { return a * b; });
  }

  // ---- scalars and integers ----
  // The scalar coefficient of x, or an error at pos if x has a (possibly) non-zero other blade.
  static L as_scalar(const MV& x, std::size_t pos, const std::string& what) {
    for (int m = 1; m < kBladeCount; ++m) {
      if (!x[m].is_exact_zero()) {  // an unknown O(ε^N) component counts as one, too
        throw EvalError(pos, what + " must be a scalar, but it has a " + blade_key(m) +
                                 " component (" + x[m].to_string() + ")");
      }
    }
    return x[0];
  }

  // The value of x if it is an exact integer scalar; `range` describes the accepted values, for
  // the message when |x| is beyond any int64 (callers check their own range).
  static std::int64_t as_integer(const MV& x, std::size_t pos, const std::string& what,
                                 const std::string& range) {
    const L c = as_scalar(x, pos, what);
    if (!c.is_exact()) {
      throw EvalError(pos, what +
                               " must be an exact integer, not a series known up to O(\xCE\xB5^" +
                               std::to_string(c.precision()) + ")");
    }
    const auto terms = c.terms();
    if (terms.empty()) return 0;
    if (terms.size() != 1 || terms[0].first != 0) {
      throw EvalError(
          pos, what + " must be an integer, not a series in \xCE\xB5 (" + c.to_string() + ")");
    }
    const T& v = terms[0].second;
    std::string text = coefficient_string(v);
    if (text.size() > 40) text = text.substr(0, 20) + "..." + text.substr(text.size() - 10);
    if (!is_integral(v)) throw EvalError(pos, what + " must be an integer, not " + text);
    if (const auto i = small_integer(v, std::int64_t{1} << 62)) return *i;
    throw EvalError(pos, what + " " + text + " is out of range (" + range + ")");
  }

  MV divide(const MV& a, const MV& b, std::size_t pos) {
    const L d = as_scalar(b, pos, "the divisor");
    const auto terms = d.terms();
    if (terms.empty()) {
      if (d.is_exact()) throw EvalError(pos, "division by zero");
      throw EvalError(pos,
                      "division by a series with no known leading term (" + d.to_string() + ")");
    }
    if (d.is_exact() && terms.size() == 1) {  // c ε^k: exact
      const auto& [k, c] = terms[0];
      if (c == T(0)) throw EvalError(pos, "division by zero");
      const MV inverse = from_scalar(L::monomial(T(1) / c, -k));
      return multiply(a, inverse, pos);
    }
    check_product_size(a, b, pos);
    return guarded(pos, [&] {
      MV q;
      for (int m = 0; m < kBladeCount; ++m) {
        if (a[m].terms().empty() && a[m].is_exact()) continue;
        const int precision = series_precision(a[m], d);
        q = q + MV::blade(m, g4motion::divide(a[m], d, precision));
      }
      return q;
    });
  }

  // The absolute precision N (result known up to O(ε^N)) for a[m] / d: kDivisionTerms powers of
  // ε past the valuation of the quotient.
  static int series_precision(const L& numerator, const L& d) {
    const int v = numerator.terms().empty() ? numerator.precision() : numerator.valuation();
    return v - d.valuation() + kDivisionTerms;
  }

  MV power(const Node& n) {
    const MV base = eval(n.children[0]);
    const MV e = eval(n.children[1]);
    const std::int64_t k =
        as_integer(e, n.children[1].pos, "the exponent", "at most " + std::to_string(kMaxExponent));
    if (k < 0) {
      throw EvalError(n.children[1].pos, "negative exponent " + std::to_string(k) +
                                             " (only non-negative integer exponents)");
    }
    if (k > kMaxExponent) {
      throw EvalError(n.children[1].pos, "exponent " + std::to_string(k) + " exceeds the limit " +
                                             std::to_string(kMaxExponent));
    }
    // Reject at once what the size guards of the products would stop only after a long while:
    // the result's span of powers of ε is up to k times the base's, its coefficients up to k
    // times as long.
    const Size sb = size_of(base);
    const std::int64_t span = epsilon_span(base);
    if (k > 1 && (span * k > kMaxPowerSpan || sb.bits * k > kMaxBits)) {
      throw EvalError(n.pos, "result too large to compute (the power would span more than " +
                                 std::to_string(kMaxPowerSpan) +
                                 " powers of \xCE\xB5 or need "
                                 "coefficients of more than " +
                                 std::to_string(kMaxBits) + " bits)");
    }
    MV result = from_scalar(L(T(1)));
    MV square = base;
    for (std::int64_t bits = k; bits > 0; bits >>= 1) {
      if (bits & 1) result = multiply(result, square, n.pos);
      if (bits > 1) square = multiply(square, square, n.pos);
    }
    return result;
  }

  void expect_arity(const Node& n, std::size_t arity) {
    if (n.children.size() != arity) {
      throw EvalError(n.pos, n.text + "() takes " + std::to_string(arity) + " argument" +
                                 (arity == 1 ? "" : "s") + ", got " +
                                 std::to_string(n.children.size()));
    }
  }

  MV call(const Node& n) {
    if (!is_function(n.text)) {
      if (is_constant(n.text) || vars_.count(n.text)) {
        throw EvalError(n.pos, "'" + n.text + "' is not a function (use '*' to multiply)");
      }
      throw EvalError(n.pos, "unknown function '" + n.text +
                                 "' (functions: rev, grade, inner, "
                                 "outer, limit, point, translator)");
    }
    const std::string& f = n.text;
    if (f == "rev" || f == "limit") expect_arity(n, 1);
    if (f == "grade" || f == "inner" || f == "outer") expect_arity(n, 2);
    if (f == "point" || f == "translator") expect_arity(n, 3);
    std::vector<MV> args;
    for (const Node& c : n.children) args.push_back(eval(c));

    if (f == "rev") return guarded(n.pos, [&] { return args[0].reverse(); });
    if (f == "grade") {
      const std::int64_t k = as_integer(args[1], n.children[1].pos, "the grade", "0..4");
      if (k < 0 || k > 4) {
        throw EvalError(n.children[1].pos, "grade " + std::to_string(k) + " is not in 0..4");
      }
      return guarded(n.pos, [&] { return args[0].grade(static_cast<int>(k)); });
    }
    if (f == "inner" || f == "outer") {
      check_product_size(args[0], args[1], n.pos);
      return guarded(n.pos, [&] {
        return f == "inner" ? g4motion::inner(args[0], args[1]) : g4motion::outer(args[0], args[1]);
      });
    }
    if (f == "limit") return limit(args[0], n);
    // point / translator: three scalar arguments.
    std::array<L, 3> v;
    for (std::size_t i = 0; i < 3; ++i) {
      v[i] = as_scalar(args[i], n.children[i].pos, f + "() argument " + std::to_string(i + 1));
    }
    return guarded(n.pos, [&] {
      if (f == "point") return g4motion::point(L(T(1)), v[0], v[1], v[2]);
      return g4motion::translator(v[0], v[1], v[2]);
    });
  }

  MV limit(const MV& x, const Node& n) {
    MV out;
    for (int m = 0; m < kBladeCount; ++m) {
      const L& c = x[m];
      const auto terms = c.terms();
      if (!terms.empty() && terms.front().first < 0) {
        throw EvalError(n.pos, "limit: the " + blade_key(m) + " coefficient " + c.to_string() +
                                   " has negative powers of \xCE\xB5, so \xCE\xB5 \xE2\x86\x92 0 "
                                   "has no limit");
      }
      if (!c.is_exact() && c.precision() <= 0) {
        throw EvalError(n.pos, "limit: the " + blade_key(m) + " coefficient " + c.to_string() +
                                   " is not known to order \xCE\xB5^0");
      }
      const T s = guarded(n.pos, [&] { return c.standard_part(); });
      if (s != T(0)) out = out + MV::blade(m, L(s));
    }
    return out;
  }

  std::map<std::string, MV, std::less<>> vars_;
};

// ---- output ---------------------------------------------------------------------------------

template <class T>
nlohmann::ordered_json to_json(const Multivector<T>& x) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int m : kBladeOrder) {
    const auto terms = x[m].terms();
    if (terms.empty()) continue;
    nlohmann::ordered_json c = nlohmann::ordered_json::object();
    for (const auto& [p, v] : terms) c[std::to_string(p)] = coefficient_string(v);
    j[blade_key(m)] = std::move(c);
  }
  return j;
}

template <class T>
int evaluate(const std::string& source, bool json, std::ostream& out, std::ostream& err) {
  try {
    const calc::Program program = calc::parse(source);
    const Multivector<T> value = Evaluator<T>().run(program);
    if (json) {
      out << to_json(value).dump() << '\n';
      for (int m : kBladeOrder) {
        if (!value[m].is_exact()) {
          err << "g4motion calc: note: the " << blade_key(m) << " coefficient is known only up to "
              << Laurent<T>::big_o(value[m].precision()).to_string() << "\n";
        }
      }
    } else {
      out << value.to_string() << '\n';
    }
    return 0;
  } catch (const calc::ParseError& e) {
    err << "g4motion calc: malformed expression: "
        << calc::format_diagnostic(source, e.pos(), e.what());
  } catch (const calc::SourceError& e) {
    err << "g4motion calc: cannot evaluate: " << calc::format_diagnostic(source, e.pos(), e.what());
  } catch (const std::exception& e) {
    err << "g4motion calc: cannot evaluate: " << e.what() << '\n';
  }
  return 2;
}

}  // namespace

int run_calc(const Args& args, std::ostream& out, std::ostream& err) {
  bool use_float = false, json = false, options_done = false;
  std::vector<std::string> positional;
  for (const std::string& a : args) {
    if (!options_done && a == "--") {
      options_done = true;
    } else if (!options_done && (a == "--help" || a == "-h")) {
      out << kHelp;
      return 0;
    } else if (!options_done && a == "--float") {
      use_float = true;
    } else if (!options_done && a == "--json") {
      json = true;
    } else if (!options_done && a.size() > 2 && a.starts_with("--")) {
      err << "g4motion calc: unknown option '" << a << "'\n" << kHelp;
      return 2;
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 1) {
    err << "g4motion calc: expected exactly one EXPR argument, got " << positional.size()
        << " (quote the expression)\n"
        << kHelp;
    return 2;
  }
  if (use_float) return evaluate<double>(positional[0], json, out, err);
  return evaluate<cpp_rational>(positional[0], json, out, err);
}

}  // namespace g4motion::cli
