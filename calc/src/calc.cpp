// The calc language's evaluator and printers (calc.hpp); the parser is calc_parser.cpp. Names
// are resolved and expressions evaluated on Multivector<T> (T = cpp_rational, or double).
#include "g4motion/io/calc.hpp"

#include <algorithm>
#include <bit>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <system_error>
#include <utility>
#include <vector>

#include "g4motion/algebra/laurent.hpp"

namespace g4motion::io {
namespace {

using boost::multiprecision::cpp_int;
using boost::multiprecision::cpp_rational;
using calc::kDivisionTerms;
using calc::kMaxBits;
using calc::kMaxExponent;
using calc::kMaxPower;
using calc::kMaxPowerSpan;
using calc::kMaxProductWork;
using calc::kMaxProgramWork;
using calc::Node;
using calc::NodeKind;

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

// A blade named with distinct indices in any order (e31, e21, e102, ...): its mask and the sign of
// the permutation that sorts the indices (e31 = −e13, since basis vectors anticommute).
struct SignedBlade {
  int mask;
  bool negative;
};
std::optional<SignedBlade> signed_blade(std::string_view name) {
  if (const auto m = blade_mask(name)) return SignedBlade{*m, false};
  if (name.size() < 3 || name.size() > 5 || name[0] != 'e') return std::nullopt;
  int mask = 0, inversions = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    const int d = name[i] - '0';
    if (d < 0 || d > 3 || (mask & (1 << d))) return std::nullopt;
    mask |= 1 << d;
    for (std::size_t j = i + 1; j < name.size(); ++j)
      if (name[j] < name[i]) ++inversions;
  }
  return SignedBlade{mask, inversions % 2 == 1};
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

constexpr std::array<std::string_view, 9> kFunctions = {
    "rev", "grade", "inner", "outer", "limit", "translator", "point", "rotor", "weight"};
bool is_function(std::string_view name) {
  return std::find(kFunctions.begin(), kFunctions.end(), name) != kFunctions.end();
}
bool is_constant(std::string_view name) {
  return name == "eps" || name == "w" || signed_blade(name).has_value();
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
          throw CalcEvalError(s.target_pos,
                              "cannot assign to the built-in name '" + *s.target + "'");
        }
        vars_[*s.target] = value;
      }
    }
    return value;
  }

 private:
  static MV from_scalar(const L& c) { return MV::scalar(c); }

  // The value of a node; in --float mode (T = double) an error at the node where a coefficient
  // overflows double precision or becomes undefined (inf - inf, 0 * inf), never an inf or nan.
  MV eval(const Node& n) {
    MV x = eval_node(n);
    check_finite(x, n.pos);
    return x;
  }

  static void check_finite(const MV& x, std::size_t pos) {
    if constexpr (std::is_floating_point_v<T>) {
      for (int m = 0; m < kBladeCount; ++m) {
        for (const auto& term : x[m].terms()) {
          if (!std::isfinite(term.second)) {
            throw CalcEvalError(pos, "the " + blade_name(m) + " coefficient is " +
                                         coefficient_string(term.second) +
                                         " in double precision (--float); evaluate it exactly");
          }
        }
      }
    } else {
      (void)x, (void)pos;
    }
  }

  MV eval_node(const Node& n) {
    switch (n.kind) {
      case NodeKind::Number:
        return guarded(n.pos, [&] { return from_scalar(L(parse_literal<T>(n.text))); });
      case NodeKind::Name:
        return name(n);
      case NodeKind::Negate: {
        const MV x = eval(n.children[0]);
        // Negating a rational re-normalizes it (a gcd of its numerator and denominator: about
        // (limbs)², measured 0.05 s for 69 000 bits): charged to the program's budget, so that a
        // chain of minus signs on a huge number cannot add up (found by fuzzing).
        const Size sx = size_of(x);
        charge(std::max<std::int64_t>(sx.terms, 1) * (1 + sx.bits / 64) * (1 + sx.bits / 64), n.pos);
        return guarded(n.pos, [&] { return -x; });
      }
      case NodeKind::Sum: {
        MV acc = eval(n.children[0]);
        for (std::size_t k = 1; k < n.children.size(); ++k) {
          const MV x = eval(n.children[k]);
          check_sum_size(acc, x, n.op_pos[k]);
          acc = guarded(n.op_pos[k], [&] { return n.ops[k] == '+' ? acc + x : acc - x; });
          check_finite(acc, n.op_pos[k]);
        }
        return acc;
      }
      case NodeKind::Product: {
        MV acc = eval(n.children[0]);
        for (std::size_t k = 1; k < n.children.size(); ++k) {
          const MV x = eval(n.children[k]);
          acc = n.ops[k] == '*' ? multiply(acc, x, n.op_pos[k]) : divide(acc, x, n.op_pos[k]);
          check_finite(acc, n.op_pos[k]);
        }
        return acc;
      }
      case NodeKind::Power:
        return power(n);
      case NodeKind::Call:
        return call(n);
    }
    throw CalcEvalError(n.pos, "internal error: unknown node");
  }

  // Runs f, turning an exception from the algebra into an evaluation error at `pos`.
  template <class F>
  static auto guarded(std::size_t pos, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const SourceError&) {
      throw;
    } catch (const std::exception& e) {
      throw CalcEvalError(pos, e.what());
    }
  }

  MV name(const Node& n) {
    if (n.text == "eps") return from_scalar(L::epsilon());
    if (n.text == "w") return MV::blade(0b1111, L(T(1)));
    if (const auto b = signed_blade(n.text)) return MV::blade(b->mask, L(T(b->negative ? -1 : 1)));
    if (const auto it = vars_.find(n.text); it != vars_.end()) return it->second;
    if (is_function(n.text)) {
      throw CalcEvalError(n.pos, "'" + n.text + "' is a function: call it as " + n.text + "(...)");
    }
    std::string message = "unknown name '" + n.text + "'";
    if (const auto hint = blade_hint(n.text)) {
      message += " (blades are written with ascending indices: " + *hint + ")";
    } else if (n.text == "epsilon" || n.text == "e") {
      message += " (eps is \xCE\xB5)";
    } else if (n.text == "omega") {
      message += " (w or e0123 is \xCF\x89)";
    }
    throw CalcEvalError(n.pos, message);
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
  void check_product_size(const MV& a, const MV& b, std::size_t pos) {
    const Size sa = size_of(a), sb = size_of(b);
    const std::int64_t work = (sa.terms * (1 + sa.bits / 64)) * (sb.terms * (1 + sb.bits / 64));
    if (work > kMaxProductWork || sa.bits + sb.bits > kMaxBits || sa.power + sb.power > kMaxPower) {
      throw CalcEvalError(pos, "result too large to compute (the limits are about " +
                                   std::to_string(kMaxProductWork) +
                                   " coefficient-limb products "
                                   "per product, " +
                                   std::to_string(kMaxBits) +
                                   "-bit coefficients and powers of \xCE\xB5 up to \xC2\xB1" +
                                   std::to_string(kMaxPower) + ")");
    }
    charge(work, pos);
  }

  // The whole program's operations share one budget, so that many operations each under the
  // limit of one cannot add up to minutes.
  void charge(std::int64_t work, std::size_t pos) {
    program_work_ += work;
    if (program_work_ > kMaxProgramWork) {
      throw CalcEvalError(pos, "the program needs too much work (its operations together may take about " +
                                   std::to_string(kMaxProgramWork) + " coefficient-limb products)");
    }
  }

  // A quotient by a non-monomial series keeps kDivisionTerms terms, each formed from the previous
  // ones: its coefficients grow to about (kDivisionTerms + 1)·(bits of a + bits of d) bits, and
  // reducing them costs about kDivisionTerms² (limbs)² per blade of a. Counted against the same
  // limits as a product (a 37-byte quotient by a 19 000-bit series took seconds before).
  void check_division_size(const MV& a, const L& d, std::size_t pos) {
    const Size sa = size_of(a);
    std::int64_t d_bits = 0, blades = 0;
    for (const auto& term : d.terms()) d_bits = std::max(d_bits, coefficient_bits(term.second));
    for (int m = 0; m < kBladeCount; ++m) blades += a[m].terms().empty() ? 0 : 1;
    const std::int64_t quotient_bits = (kDivisionTerms + 1) * (sa.bits + d_bits);
    const std::int64_t limbs = 1 + quotient_bits / 64;
    const std::int64_t work = std::max<std::int64_t>(blades, 1) * kDivisionTerms * kDivisionTerms * limbs * limbs;
    if (work > kMaxProductWork || quotient_bits > kMaxBits) {
      throw CalcEvalError(pos, "result too large to compute (a quotient by this series would need about " +
                                   std::to_string(quotient_bits) + "-bit coefficients; the limits are about " +
                                   std::to_string(kMaxProductWork) + " coefficient-limb products per operation and " +
                                   std::to_string(kMaxBits) + "-bit coefficients)");
    }
    charge(work, pos);
  }

  // A sum of rationals reduces each result coefficient by a gcd of numbers as long as both
  // operands' together: about 4 × (terms) × (limbs of a + limbs of b)² in the units of a product's
  // work (measured: a sum of an 86 000-bit rational took 1.2 s). Counted against the limit of one
  // operation and the program's budget like a product.
  void check_sum_size(const MV& a, const MV& b, std::size_t pos) {
    const Size sa = size_of(a), sb = size_of(b);
    const std::int64_t limbs = 2 + (sa.bits + sb.bits) / 64;
    const std::int64_t work = 4 * std::max<std::int64_t>(std::min(sa.terms, sb.terms), 1) * limbs * limbs;
    if (work > kMaxProductWork) {
      throw CalcEvalError(pos, "result too large to compute (a sum of " + std::to_string(sa.bits) + "- and " +
                                   std::to_string(sb.bits) + "-bit coefficients; the limit is about " +
                                   std::to_string(kMaxProductWork) + " coefficient-limb products per operation)");
    }
    charge(work, pos);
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
        throw CalcEvalError(pos, what + " must be a scalar, but it has a " + blade_name(m) +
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
      throw CalcEvalError(pos,
                          what + " must be an exact integer, not a series known up to O(\xCE\xB5^" +
                              std::to_string(c.precision()) + ")");
    }
    const auto terms = c.terms();
    if (terms.empty()) return 0;
    if (terms.size() != 1 || terms[0].first != 0) {
      throw CalcEvalError(
          pos, what + " must be an integer, not a series in \xCE\xB5 (" + c.to_string() + ")");
    }
    const T& v = terms[0].second;
    std::string text = coefficient_string(v);
    if (text.size() > 40) text = text.substr(0, 20) + "..." + text.substr(text.size() - 10);
    if (!is_integral(v)) throw CalcEvalError(pos, what + " must be an integer, not " + text);
    if (const auto i = small_integer(v, std::int64_t{1} << 62)) return *i;
    throw CalcEvalError(pos, what + " " + text + " is out of range (" + range + ")");
  }

  MV divide(const MV& a, const MV& b, std::size_t pos) {
    const L d = as_scalar(b, pos, "the divisor");
    const auto terms = d.terms();
    if (terms.empty()) {
      if (d.is_exact()) throw CalcEvalError(pos, "division by zero");
      throw CalcEvalError(
          pos, "division by a series with no known leading term (" + d.to_string() + ")");
    }
    if (d.is_exact() && terms.size() == 1) {  // c ε^k: exact
      const auto& [k, c] = terms[0];
      if (c == T(0)) throw CalcEvalError(pos, "division by zero");
      const MV inverse = from_scalar(L::monomial(T(1) / c, -k));
      return multiply(a, inverse, pos);
    }
    check_division_size(a, d, pos);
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
      throw CalcEvalError(n.children[1].pos, "negative exponent " + std::to_string(k) +
                                                 " (only non-negative integer exponents)");
    }
    if (k > kMaxExponent) {
      throw CalcEvalError(
          n.children[1].pos,
          "exponent " + std::to_string(k) + " exceeds the limit " + std::to_string(kMaxExponent));
    }
    // Reject at once what the size guards of the products would stop only after a long while:
    // the result's span of powers of ε is up to k times the base's, its coefficients up to k
    // times as long.
    const Size sb = size_of(base);
    const std::int64_t span = epsilon_span(base);
    if (k > 1 && (span * k > kMaxPowerSpan || sb.bits * k > kMaxBits)) {
      throw CalcEvalError(n.pos, "result too large to compute (the power would span more than " +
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
      throw CalcEvalError(n.pos, n.text + "() takes " + std::to_string(arity) + " argument" +
                                     (arity == 1 ? "" : "s") + ", got " +
                                     std::to_string(n.children.size()));
    }
  }

  MV call(const Node& n) {
    if (!is_function(n.text)) {
      if (is_constant(n.text) || vars_.count(n.text)) {
        throw CalcEvalError(n.pos, "'" + n.text + "' is not a function (use '*' to multiply)");
      }
      throw CalcEvalError(n.pos, "unknown function '" + n.text +
                                     "' (functions: rev, grade, inner, "
                                     "outer, limit, point, translator, rotor, weight)");
    }
    const std::string& f = n.text;
    if (f == "rev" || f == "limit" || f == "weight") expect_arity(n, 1);
    if (f == "rotor") expect_arity(n, 5);
    if (f == "grade" || f == "inner" || f == "outer") expect_arity(n, 2);
    if (f == "point" || f == "translator") expect_arity(n, 3);
    std::vector<MV> args;
    for (const Node& c : n.children) args.push_back(eval(c));

    if (f == "rev") return guarded(n.pos, [&] { return args[0].reverse(); });
    if (f == "grade") {
      const std::int64_t k = as_integer(args[1], n.children[1].pos, "the grade", "0..4");
      if (k < 0 || k > 4) {
        throw CalcEvalError(n.children[1].pos, "grade " + std::to_string(k) + " is not in 0..4");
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
    if (f == "weight") return weight(args[0], n);
    if (f == "rotor") {
      // rotor(ax, ay, az, c, s) = c + s (ax e23 + ay e31 + az e12): eq. (3), the rotation through γ
      // about the axis a when a is a unit vector, c = cos(γ/2) and s = sin(γ/2) (it is then a unit
      // element, R̄R = c² + s²|a|² = 1; other arguments give the same even element, not unit).
      std::array<L, 5> r;
      for (std::size_t i = 0; i < 5; ++i)
        r[i] = as_scalar(args[i], n.children[i].pos, "rotor() argument " + std::to_string(i + 1));
      return guarded(n.pos, [&] {
        MV out = MV::scalar(r[3]);
        out += MV::blade(0b1100, r[4] * r[0]);   // e23
        out += MV::blade(0b1010, -(r[4] * r[1]));  // e31 = −e13
        out += MV::blade(0b0110, r[4] * r[2]);   // e12
        return out;
      });
    }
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

  // w(P) of Section 2: the e0 coefficient W of a vector P = W e0 + X e1 + Y e2 + Z e3, as a scalar.
  MV weight(const MV& x, const Node& n) {
    for (int m = 0; m < kBladeCount; ++m) {
      if (std::popcount(static_cast<unsigned>(m)) != 1 && !x[m].is_exact_zero()) {
        throw CalcEvalError(n.pos, "weight: the argument must be a vector (W e0 + X e1 + Y e2 + Z e3), "
                                   "but it has a " + blade_name(m) + " component (" +
                                   x[m].to_string() + ")");
      }
    }
    return MV::scalar(x[0b0001]);
  }

  MV limit(const MV& x, const Node& n) {
    MV out;
    for (int m = 0; m < kBladeCount; ++m) {
      const L& c = x[m];
      const auto terms = c.terms();
      if (!terms.empty() && terms.front().first < 0) {
        throw CalcEvalError(n.pos,
                            "limit: the " + blade_name(m) + " coefficient " + c.to_string() +
                                " has negative powers of \xCE\xB5, so \xCE\xB5 \xE2\x86\x92 0 "
                                "has no limit");
      }
      if (!c.is_exact() && c.precision() <= 0) {
        throw CalcEvalError(n.pos, "limit: the " + blade_name(m) + " coefficient " + c.to_string() +
                                       " is not known to order \xCE\xB5^0");
      }
      const T s = guarded(n.pos, [&] { return c.standard_part(); });
      if (s != T(0)) out = out + MV::blade(m, L(s));
    }
    return out;
  }

  std::map<std::string, MV, std::less<>> vars_;
  std::int64_t program_work_ = 0;  ///< the work of the products so far (kMaxProgramWork)
};

// ---- output ---------------------------------------------------------------------------------

template <class T>
nlohmann::ordered_json json_of(const Multivector<T>& x) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int m : kBladePrintOrder) {
    const auto terms = x[m].terms();
    if (terms.empty()) continue;
    nlohmann::ordered_json c = nlohmann::ordered_json::object();
    for (const auto& [p, v] : terms) c[std::to_string(p)] = coefficient_string(v);
    j[blade_name(m)] = std::move(c);
  }
  return j;
}

template <class T>
std::vector<std::string> notes_of(const Multivector<T>& x) {
  std::vector<std::string> notes;
  for (int m : kBladePrintOrder) {
    if (!x[m].is_exact()) {
      notes.push_back("the " + blade_name(m) + " coefficient is known only up to " +
                      Laurent<T>::big_o(x[m].precision()).to_string());
    }
  }
  return notes;
}

// The inverse of coefficient_string, for calc_value_from_json.
template <class T>
std::optional<T> read_coefficient(const std::string& text);

template <>
std::optional<cpp_rational> read_coefficient<cpp_rational>(const std::string& text) {
  // "[-]digits" or "[-]digits/digits" with a non-zero denominator, as cpp_rational::str() writes.
  const std::size_t slash = text.find('/');
  const auto is_integer = [](std::string_view s, bool allow_sign) {
    if (allow_sign && !s.empty() && s[0] == '-') s.remove_prefix(1);
    return !s.empty() &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (slash == std::string::npos) {
    if (!is_integer(text, true)) return std::nullopt;
    return cpp_rational(cpp_int(text));
  }
  const std::string num = text.substr(0, slash), den = text.substr(slash + 1);
  if (!is_integer(num, true) || !is_integer(den, false)) return std::nullopt;
  const cpp_int d(den);
  if (d == 0) return std::nullopt;
  return cpp_rational(cpp_int(num), d);
}
template <>
std::optional<double> read_coefficient<double>(const std::string& text) {
  double value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

// RFC 6901 escaping of one reference token.
std::string pointer_token(const std::string& key) {
  std::string s;
  for (char c : key) {
    if (c == '~') {
      s += "~0";
    } else if (c == '/') {
      s += "~1";
    } else {
      s += c;
    }
  }
  return s;
}

template <class T>
Multivector<T> value_from_json(const nlohmann::json& j) {
  using L = Laurent<T>;
  if (!j.is_object()) throw InputError("", "expected an object {\"<blade>\": {...}, ...}");
  Multivector<T> x;
  for (const auto& [blade, series] : j.items()) {
    const std::string where = "/" + pointer_token(blade);
    const std::optional<int> mask = blade == "1" ? std::optional<int>(0) : blade_mask(blade);
    if (!mask) throw InputError(where, "unknown blade '" + blade + "' (1, e0, e1, ..., e0123)");
    if (!series.is_object()) {
      throw InputError(where, "expected an object {\"<eps exponent>\": \"<coefficient>\", ...}");
    }
    L c;
    for (const auto& [power, coefficient] : series.items()) {
      const std::string at = where + "/" + pointer_token(power);
      int p = 0;
      const auto [ptr, ec] = std::from_chars(power.data(), power.data() + power.size(), p);
      if (ec != std::errc() || ptr != power.data() + power.size() || power.empty() ||
          std::to_string(p) != power) {
        throw InputError(at, "'" + power + "' is not an integer exponent of eps");
      }
      const nlohmann::json& text = coefficient;
      if (!text.is_string()) throw InputError(at, "expected the coefficient as a string");
      const std::optional<T> v = read_coefficient<T>(text.get<std::string>());
      if (!v) throw InputError(at, "'" + text.get<std::string>() + "' is not a coefficient");
      c = c + L::monomial(*v, p);
    }
    x = x + Multivector<T>::blade(*mask, c);
  }
  return x;
}

}  // namespace

template <class T>
Multivector<T> evaluate_calc_as(std::string_view program) {
  if (program.size() > limits::kMaxCalcProgramBytes)
    throw CalcParseError(limits::kMaxCalcProgramBytes,
                         "the program is " + std::to_string(program.size()) + " bytes, more than the limit of " +
                             std::to_string(limits::kMaxCalcProgramBytes) + " bytes");
  return Evaluator<T>().run(calc::parse(program));
}
template CalcExact evaluate_calc_as<cpp_rational>(std::string_view);
template CalcFloat evaluate_calc_as<double>(std::string_view);

CalcValue evaluate_calc(std::string_view program, CalcMode mode) {
  if (mode == CalcMode::floating) return evaluate_calc_as<double>(program);
  return evaluate_calc_as<cpp_rational>(program);
}

std::string to_text(const CalcValue& value) {
  return std::visit([](const auto& x) { return x.to_string(); }, value);
}

nlohmann::ordered_json to_json(const CalcValue& value) {
  return std::visit([](const auto& x) { return json_of(x); }, value);
}

std::vector<std::string> truncation_notes(const CalcValue& value) {
  return std::visit([](const auto& x) { return notes_of(x); }, value);
}

CalcValue calc_value_from_json(const nlohmann::json& j, CalcMode mode) {
  if (mode == CalcMode::floating) return value_from_json<double>(j);
  return value_from_json<cpp_rational>(j);
}

std::string format_calc_error(std::string_view program, const SourceError& error) {
  const bool malformed = dynamic_cast<const CalcParseError*>(&error) != nullptr;
  return (malformed ? "malformed expression: " : "cannot evaluate: ") +
         calc::format_diagnostic(program, error.position(), error.what());
}

}  // namespace g4motion::io
