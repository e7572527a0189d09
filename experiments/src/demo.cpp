// Lemma 2.4 of Mullineux, Cripps & Cross (CAGD 2018) in exact arithmetic: the demonstration of
// `g4motion demo` (demo.hpp).
#include "g4motion/experiments/demo.hpp"

#include <algorithm>
#include <array>
#include <boost/multiprecision/cpp_int.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "g4motion/algebra/laurent.hpp"
#include "g4motion/algebra/multivector.hpp"

namespace g4motion::experiments {
namespace {

using Q = boost::multiprecision::cpp_rational;
using L = Laurent<Q>;
using MV = Multivector<Q>;
using Vec = std::array<Q, 3>;

MV vec(const Vec& v) { return g4motion::point<Q>(L(), v[0], v[1], v[2]); }
Q dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
std::string str(const Vec& v) {
  return "(" + v[0].str() + ", " + v[1].str() + ", " + v[2].str() + ")";
}
// True if x has no known term outside the vector blades e0, e1, e2, e3.
bool is_vector(const MV& x) {
  for (int m = 0; m < kBladeCount; ++m) {
    if (blade_grade(m) != 1 && !x[m].is_zero()) return false;
  }
  return true;
}

// Collects the lines of the report: text written with << as to a std::ostream (each '\n' ends a
// line), and the checks.
class Recorder {
 public:
  template <class X>
  Recorder& operator<<(const X& x) {
    std::ostringstream os;
    os << x;
    pending_ += os.str();
    for (std::size_t nl; (nl = pending_.find('\n')) != std::string::npos;
         pending_.erase(0, nl + 1)) {
      report_.lines.push_back(pending_.substr(0, nl));
    }
    return *this;
  }
  // The line "    check: <claim> ✓" or "    check: <claim>  FAILED", and the result.
  void check(const std::string& claim, bool holds) {
    *this << "    check: " << claim << (holds ? " \xE2\x9C\x93" : "  FAILED") << '\n';
    report_.checks.push_back({claim, holds});
  }
  DemoReport finish() {
    *this << '\n' << (report_.all_passed() ? "all checks passed" : "SOME CHECKS FAILED") << '\n';
    return std::move(report_);
  }

 private:
  DemoReport report_;
  std::string pending_;
};

}  // namespace

bool DemoReport::all_passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const DemoCheck& c) { return c.holds; });
}

DemoReport lemma_2_4_demo() {
  Recorder out;
  const Q c(3, 5), s(4, 5);                   // cos, sin of half the rotation angle
  const Vec a = {Q(2, 3), Q(1, 3), Q(2, 3)};  // a rational unit axis
  const Vec d = {Q(2), Q(-1), Q(4)};          // translation through d, u = d/2
  const Vec u = {d[0] / 2, d[1] / 2, d[2] / 2};
  const Vec v = {Q(1), Q(2), Q(3)};  // P = e0 + v, the point (1, 2, 3)
  const L eps = L::epsilon();

  const MV R = rotor<Q>(c, s, a[0], a[1], a[2]);
  const MV T = translator<Q>(d[0], d[1], d[2]);
  const MV P = point<Q>(Q(1), v[0], v[1], v[2]);
  const MV one = MV::scalar(L(Q(1)));

  out << "g4motion demo: Lemma 2.4 of Mullineux, Cripps & Cross (CAGD 2018), in exact arithmetic\n"
      << "  (G4: e0\xC2\xB2 = \xCE\xB5\xE2\x81\xBB\xC2\xB9, e1\xC2\xB2 = e2\xC2\xB2 = e3\xC2\xB2 = "
         "1;"
      << " coefficients are Laurent series in \xCE\xB5 over the rationals)\n\n";
  out << "R = c + s(a1 e23 + a2 e31 + a3 e12), c = 3/5, s = 4/5, a = " << str(a) << ":\n"
      << "  R = " << R << '\n';
  out.check("R\xCC\x84R = 1", R.reverse() * R == one);
  out << "T = 1 + \xC2\xBD\xCE\xB5 e0 d through d = " << str(d) << " (u = d/2):\n"
      << "  T = " << T << '\n';
  const MV TbarT = T.reverse() * T;
  out << "  T\xCC\x84T = " << TbarT << "  (unity to leading order only)\n";
  out.check("T\xCC\x84T = 1 + \xCE\xB5|u|\xC2\xB2", TbarT == one + MV::scalar(eps * dot(u, u)));
  out << "P = e0 + v, v = " << str(v) << ":  P = " << P << "\n\n";

  // ---- (i) ----
  out << "Lemma 2.4 (i): w(U\xCC\x84PU) = w(P) = 1\n";
  const MV TPT = act(T, P);
  out << "  T\xCC\x84PT = " << TPT << '\n';
  // The proof's closed form, built from u and v independently of the product above.
  const MV U = vec(u), V = vec(v);
  const MV closed = MV::blade(1, L(Q(1)) - eps * dot(u, u) - eps * (2 * dot(u, v))) + U * L(Q(2)) +
                    V - U * V * U * eps;
  out.check("= [1 - \xCE\xB5u\xC2\xB2 - 2\xCE\xB5(u\xC2\xB7v)]e0 + (2u + v) - \xCE\xB5uvu (proof)",
            TPT == closed);
  out << "  w(T\xCC\x84PT) = " << weight(TPT) << " \xE2\x86\x92 " << weight(TPT).standard_part()
      << " as \xCE\xB5 \xE2\x86\x92 0\n";
  const MV RPR = act(R, P);
  out << "  R\xCC\x84PR = " << RPR << "   w = " << weight(RPR) << '\n';
  out.check("w(R\xCC\x84PR) = 1 exactly", weight(RPR) == L(Q(1)));
  const MV S = R * T;  // rotate about the origin, then translate through d (conventions.md)
  const MV SPS = act(S, P);
  out << "  S = RT:  S\xCC\x84PS = " << SPS << '\n';
  out << "  w(S\xCC\x84PS) = " << weight(SPS) << '\n';
  const MV lim = SPS.limit();
  const std::array<Q, 3> x = cartesian(lim);
  out << "  \xCE\xB5 \xE2\x86\x92 0:  " << lim << "  =  the point " << str(x) << '\n';
  // Independently: Rodrigues' formula with cos γ = c² − s², sin γ = 2cs, then add d.
  const Q cg = c * c - s * s, sg = 2 * c * s;
  const Vec axv = cross(a, v);
  Vec expect;
  for (int i = 0; i < 3; ++i)
    expect[i] = v[i] * cg + axv[i] * sg + a[i] * dot(a, v) * (1 - cg) + d[i];
  out.check("= rotation of v through \xCE\xB3 about a, then + d (Rodrigues)", x == expect);
  out.check("w \xE2\x86\x92 1 and no negative powers", weight(SPS).standard_part() == 1);

  // ---- (ii) ----
  const Vec d2 = {Q(-2), Q(6), Q(0)};
  const MV U2 = T, V2 = R * translator<Q>(d2[0], d2[1], d2[2]);
  out << "\nLemma 2.4 (ii): Q = \xC2\xBD(U\xCC\x84PV + V\xCC\x84PU) is a point with w(Q) = c "
         "w(P),\n"
      << "  c the cosine of half the rotation angle of VU\xCC\x84; here U = T, V = R T(d'), d' = "
      << str(d2) << '\n';
  const MV Qp = (U2.reverse() * P * V2 + V2.reverse() * P * U2) * L(Q(1, 2));
  out << "  Q = " << Qp << '\n';
  out.check("Q is a vector (grades 0, 2, 3, 4 vanish)", is_vector(Qp));
  out << "  w(Q) = " << weight(Qp) << " \xE2\x86\x92 " << weight(Qp).standard_part() << '\n';
  const MV VU = V2 * U2.reverse();
  out << "  VU\xCC\x84 = " << VU << '\n';
  out.check("w(Q) \xE2\x86\x92 c = 3/5 = scalar part of VU\xCC\x84 at \xCE\xB5\xE2\x81\xB0",
            weight(Qp).standard_part() == c && VU[0].standard_part() == c);

  return out.finish();
}

}  // namespace g4motion::experiments
