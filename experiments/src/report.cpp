// report.md of the reproduction (report.hpp): written from results.json's content alone, plus the
// examples document's report data (the errata's figures and the notes, as templates).
#include "g4motion/experiments/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "g4motion/algebra/instruction_set.hpp"
#include "g4motion/experiments/compare.hpp"
#include "g4motion/experiments/reproduction.hpp"
#include "g4motion/io/errors.hpp"

namespace g4motion::experiments {

namespace {

// The name of the method that holds `role` (methods.hpp), "" when none does.
std::string holder(MethodRole role) {
  const Method* m = method_with(role);
  return m ? m->name : std::string();
}

// "`a`, `b` and `c`" (with each method's origin in brackets when `origins`): the registered
// methods that `keep` accepts, in registry order.
template <class Keep>
std::string method_list(Keep keep, bool origins) {
  std::vector<std::string> items;
  for (const Method& m : method_registry())
    if (keep(m))
      items.push_back("`" + m.name + "`" +
                      (origins && !m.origin.empty() ? " (" + m.origin + ")" : std::string()));
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return out;
}


using io::InputError;
using io::Json;

constexpr const char* kFdSchemes[] = {"forward_backward", "three_point", "central"};

std::string f3(double x) { return fmt::format("{:.3f}", x + 0.0); }
std::string f6(double x) { return fmt::format("{:.6f}", x + 0.0); }
std::string f5(double x) { return fmt::format("{:.5f}", x + 0.0); }
std::string g3(double x) { return fmt::format("{:.2e}", x + 0.0); }
std::string v5(const Json& v) { return fmt::format("({}, {}, {})", f5(v[0]), f5(v[1]), f5(v[2])); }
std::string vg(const Json& v) {
  std::string s = "(";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + fmt::format("{:g}", v[i].get<double>());
  return s + ")";
}

// The value of one placeholder "POINTER[:SPEC]".
std::string placeholder_value(const std::string& body, const Json& values,
                              const std::string& where) {
  const std::size_t colon = body.find(':');
  const std::string ptr = body.substr(0, colon);
  const std::string spec = colon == std::string::npos ? std::string() : body.substr(colon + 1);
  if (ptr.empty() || ptr[0] != '/')
    throw InputError(where, "placeholder {" + body + "}: the pointer must start with '/'");
  const Json* v = nullptr;
  try {
    v = &values.at(Json::json_pointer(ptr));
  } catch (const Json::exception&) {
    throw InputError(where, "placeholder {" + body + "}: results.json has no value at " + ptr);
  }
  try {
    if (v->is_string()) {
      if (!spec.empty()) return fmt::format(fmt::runtime("{:" + spec + "}"), v->get<std::string>());
      return v->get<std::string>();
    }
    if (v->is_number_integer())
      return fmt::format(fmt::runtime("{:" + spec + "}"), v->get<long long>());
    if (v->is_number()) return fmt::format(fmt::runtime("{:" + spec + "}"), v->get<double>() + 0.0);
  } catch (const fmt::format_error& e) {
    throw InputError(where,
                     "placeholder {" + body + "}: bad format '" + spec + "' (" + e.what() + ")");
  }
  throw InputError(
      where, "placeholder {" + body + "}: the value at " + ptr + " is not a number or a string");
}

const std::string& note_text(const Json& j, const std::string& pointer) {
  if (!j.is_string()) throw InputError(pointer, "must be a string (a markdown template)");
  return j.get_ref<const std::string&>();
}

}  // namespace

std::string substitute_placeholders(const std::string& text, const Json& values,
                                    const std::string& pointer) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
      out += c;
      ++i;
      continue;
    }
    if (c == '}')
      throw InputError(pointer, "unmatched '}' at offset " + std::to_string(i) + " (write '}}')");
    if (c != '{') {
      out += c;
      continue;
    }
    const std::size_t close = text.find('}', i + 1);
    if (close == std::string::npos)
      throw InputError(pointer,
                       "unterminated placeholder at offset " + std::to_string(i) + " (write '{{')");
    out += placeholder_value(text.substr(i + 1, close - i - 1), values, pointer);
    i = close;
  }
  return out;
}

std::map<std::string, double> read_errata_fd_deviations(const Json& e, const std::string& ptr) {
  std::map<std::string, double> out;
  if (!e.is_object() || !e.contains("errata_fd_deviations")) return out;
  const Json& d = e["errata_fd_deviations"];
  const std::string p = ptr + "/errata_fd_deviations";
  if (!d.is_object()) throw InputError(p, "must be an object {scheme: worst deviation}");
  io::reject_unknown_fields(d, p, {"forward_backward", "three_point", "central"},
                            " (the schemes are forward_backward, three_point, central)");
  for (const char* scheme : kFdSchemes) {
    if (!d.contains(scheme)) continue;
    const double x = io::read_number(d[scheme], p + "/" + scheme);
    if (!(x > 0)) throw InputError(p + "/" + scheme, "must be a positive number");
    out[scheme] = x;
  }
  return out;
}

ReportData read_report_data(const Json& doc) {
  ReportData data;
  if (doc.contains("errata_fd_note"))
    data.errata_fd_note = note_text(doc["errata_fd_note"], "/errata_fd_note");
  if (doc.contains("report_notes")) {
    const Json& n = doc["report_notes"];
    if (!n.is_array()) throw InputError("/report_notes", "must be an array of markdown templates");
    for (std::size_t i = 0; i < n.size(); ++i)
      data.notes.push_back(note_text(n[i], "/report_notes/" + std::to_string(i)));
  }
  if (doc.contains("examples") && doc["examples"].is_object())
    for (auto it = doc["examples"].begin(); it != doc["examples"].end(); ++it) {
      auto d = read_errata_fd_deviations(it.value(), "/examples/" + io::escape_pointer(it.key()));
      if (!d.empty()) data.errata_fd_deviations[it.key()] = std::move(d);
    }
  return data;
}

namespace {

// The table of every comparison method on one example (results.json's "methods", "body").
std::string method_table(const Json& e) {
  std::ostringstream r;
  const Json& body = e["body"];
  r << "\n### Every comparison method (`g4motion compare`'s methods and metrics)\n\n"
    << "Body: mass " << fmt::format("{:g}", body["mass"].get<double>()) << ", centre "
    << vg(body["centre"]) << ", inertia rows " << vg(body["inertia"][0]) << ", "
    << vg(body["inertia"][1]) << ", " << vg(body["inertia"][2])
    << ". Energies are the covariant-acceleration energy ∫⟨∇_V V, ∇_V V⟩ dt and the swept energy "
       "∫∫|ẍ|² dm dt; the ratio is to `"
    << holder(MethodRole::reference_optimum)
    << "`, the least-energy motion through the same "
       "constraints. Residuals are the worst over the constrained parameters (position, rotation "
       "angle, velocity, angular velocity).\n\n"
    << "| method | meets constraints | residuals (r / rot / v / Ω) | energy | ratio to optimum | "
       "swept energy | path length | max speed | max \\|Ω\\| | max distance from the Bézier path "
       "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  const Json& methods = e["methods"];
  // In the registry's order (results.json's object is sorted by name), then any other.
  std::vector<std::string> order;
  for (const Method& entry : method_registry())
    if (methods.contains(entry.name)) order.push_back(entry.name);
  for (auto it = methods.begin(); it != methods.end(); ++it)
    if (std::find(order.begin(), order.end(), it.key()) == order.end()) order.push_back(it.key());
  for (const std::string& name : order) {
    const Json& m = methods[name];
    r << "| " << name << " | ";
    if (m["status"] != "ok") {
      r << "failed: " << m["reason"].get<std::string>() << " | | | | | | | | |\n";
      continue;
    }
    auto opt = [](const Json& v, int digits) {
      return v.is_null() ? std::string("–") : fmt::format("{:.{}f}", v.get<double>() + 0.0, digits);
    };
    r << (m["meets_constraints"].get<bool>() ? "yes" : "**no**") << " | "
      << g3(m["residual_position"]) << " / " << g3(m["residual_rotation"]) << " / "
      << g3(m["residual_velocity"]) << " / " << g3(m["residual_angular_velocity"]) << " | "
      << fmt::format("{:.5g}", m["energy_acc"].get<double>()) << " | " << opt(m["energy_ratio"], 4)
      << " | " << fmt::format("{:.5g}", m["energy_swept"].get<double>()) << " | "
      << f3(m["path_length"]) << " | " << f3(m["max_speed"]) << " | " << f3(m["max_angular_speed"])
      << " | " << opt(m["path_deviation"], 3) << " |\n";
  }
  const std::string optimum = holder(MethodRole::reference_optimum);
  if (methods.contains(optimum) && methods[optimum]["status"] == "ok" &&
      !methods[optimum]["energy_error"].is_null())
    r << "\nThe optimum's discretisation error (|E_K − E_2K|, the spans halved): "
      << g3(methods[optimum]["energy_error"]) << ".\n";
  return r.str();
}

// The energy ratios of every method on every example (what they say about the paper's own
// examples is a note of the examples document).
std::string energy_ratio_table(const Json& examples) {
  std::ostringstream r;
  std::vector<std::string> names;
  for (const Method& entry : method_registry()) names.push_back(entry.name);
  const std::string paper_motion = holder(MethodRole::path_reference);
  r << "## The methods against the optimum\n\n"
    << "Covariant-acceleration energy of each method relative to `"
    << holder(MethodRole::reference_optimum) << "` (the least-energy "
       "motion through the same constraints, for the example's body); ✗ marks a method that "
       "misses a constraint, – one that failed.\n\n| example |";
  for (const std::string& n : names) r << " " << n << " |";
  r << "\n|---|";
  for (std::size_t i = 0; i < names.size(); ++i) r << "---|";
  r << "\n";
  double lo = 0, hi = 0;
  bool any = false;
  for (auto it = examples.begin(); it != examples.end(); ++it) {
    r << "| " << it.key() << " |";
    const Json& methods = it.value()["methods"];
    for (const std::string& n : names) {
      if (!methods.contains(n) || methods[n]["status"] != "ok" || methods[n]["energy_ratio"].is_null()) {
        r << " – |";
        continue;
      }
      const double ratio = methods[n]["energy_ratio"].get<double>();
      r << " " << fmt::format("{:.3f}", ratio) << (methods[n]["meets_constraints"].get<bool>() ? "" : " ✗")
        << " |";
      if (n == paper_motion) {
        lo = any ? std::min(lo, ratio) : ratio;
        hi = any ? std::max(hi, ratio) : ratio;
        any = true;
      }
    }
    r << "\n";
  }
  if (any)
    r << "\nThe paper's Bézier motion (`" << paper_motion << "`) takes " << fmt::format("{:.2f}", lo) << "–"
      << fmt::format("{:.2f}", hi)
      << " times the least covariant-acceleration energy on these examples. The per-example "
         "tables above give the other metrics.\n\n";
  return r.str();
}

// A number at 5 decimals, with round-off below the last digit shown as 0 (not −0); a vector of
// them; "–" for null.
std::string f5z(const Json& x) {
  const std::string t = f5(x.get<double>());
  return t == "-0.00000" ? std::string("0.00000") : t;
}
std::string v5z(const Json& v) {
  return fmt::format("({}, {}, {})", f5z(v[0]), f5z(v[1]), f5z(v[2]));
}
std::string opt_f5(const Json& x) { return x.is_null() ? std::string("–") : f5z(x); }

// The extension beyond the paper (reproduction.hpp, zero_end_acceleration_extension): the
// example solved again with zero end accelerations, beside its own motion.
std::string zero_end_acceleration_section(const Json& x) {
  const std::string name = x["example"].get<std::string>();
  const Json& o = x["original"];
  const Json& z = x["zero_end_accelerations"];
  std::ostringstream r;
  r << "## Extension beyond the paper: " << name << " with zero end accelerations\n\n"
    << "*This section is not a reproduction: the paper constrains only the end poses and "
       "velocities.* Its construction (Theorem 5.1) fixes the first two and the last two control "
       "poses, and the end accelerations are whatever the remaining control poses give. Here "
    << name
    << " is solved again with the same poses and velocities and, in addition, zero acceleration "
       "a = 0 of the reference point and zero angular acceleration α = dΩ/dt = 0 at both ends "
       "(derivatives with respect to the motion parameter): the third control pose from each end "
       "comes from the closed form past Theorem 5.1 (`fitting/end_construction.hpp`, derived in "
       "`papers/mullineux2018/acceleration.md`), and the "
       "degree is the default one, which counts the accelerations ("
    << o["degree"].get<int>() << " → " << z["degree"].get<int>()
    << "). Since d|v|/dt = v·a/|v| and d|Ω|/dt = Ω·α/|Ω|, the speed and the angular speed then "
       "leave their start values and reach their end values with zero slope: a smooth start and "
       "stop. Everything is measured with the exact kinematics (`motion/kinematics.hpp`).\n\n"
    << "| | " << name << " (the paper's motion) | with a = α = 0 at the ends |\n|---|---|---|\n"
    << "| degree | " << o["degree"].get<int>() << " | " << z["degree"].get<int>() << " |\n";
  for (const char* end : {"t0", "t1"}) {
    const std::string t = std::string(end) == "t0" ? "0" : "1";
    const Json& oe = o["end_accelerations"][end];
    const Json& ze = z["end_accelerations"][end];
    r << "| a(" << t << ") | " << v5z(oe["acceleration"]) << " | " << v5z(ze["acceleration"])
      << " |\n"
      << "| α(" << t << ") | " << v5z(oe["angular_acceleration"]) << " | "
      << v5z(ze["angular_acceleration"]) << " |\n"
      << "| d\\|v\\|/dt, d\\|Ω\\|/dt at t = " << t << " | " << opt_f5(o["end_slopes"][end]["speed"])
      << ", " << opt_f5(o["end_slopes"][end]["angular_speed"]) << " | "
      << opt_f5(z["end_slopes"][end]["speed"]) << ", "
      << opt_f5(z["end_slopes"][end]["angular_speed"]) << " |\n";
  }
  const Json& w = x["worst_end_acceleration"];
  auto peak = [](const Json& p) {
    return fmt::format("{} (t = {:.3f})", f5(p["value"].get<double>()), p["t"].get<double>() + 0.0);
  };
  auto misses = [](const Json& res) {
    std::string s = g3(res["position"]) + " / " + g3(res["rotation_rad"]) + " / " +
                    g3(res["velocity"]) + " / " + g3(res["angular_velocity"]);
    return s + (res.contains("acceleration")
                    ? " / " + g3(res["acceleration"]) + " / " + g3(res["angular_acceleration"])
                    : std::string(" / – / –"));
  };
  r << "| largest \\|a\\|, \\|α\\| at the ends | " << g3(w["original"]["acceleration"]) << ", "
    << g3(w["original"]["angular_acceleration"]) << " | "
    << g3(w["zero_end_accelerations"]["acceleration"]) << ", "
    << g3(w["zero_end_accelerations"]["angular_acceleration"]) << " |\n"
    << "| peak speed max \\|v\\| | " << peak(o["peak_speed"]) << " | " << peak(z["peak_speed"])
    << " |\n"
    << "| peak angular speed max \\|Ω\\| | " << peak(o["peak_angular_speed"]) << " | "
    << peak(z["peak_angular_speed"]) << " |\n"
    << "| covariant-acceleration energy | " << fmt::format("{:.5g}", o["energy_acc"].get<double>())
    << " | " << fmt::format("{:.5g}", z["energy_acc"].get<double>()) << " |\n"
    << "| path length of the reference point | " << f3(o["path_length"]) << " | "
    << f3(z["path_length"]) << " |\n"
    << "| worst miss of the constraints (r / rot / v / Ω / a / α) | " << misses(o["residuals"])
    << " | " << misses(z["residuals"]) << " |\n\n"
    << "The peaks are the maxima over the domain (a grid refined by golden-section search, "
       "`motion/metrics.hpp`), the energy is that of the tables \"Every comparison method\" for "
       "the example's body, and the misses are Euclidean norms (the rotation as an angle in "
       "radians) at the constrained parameters. Control poses of the motion with zero end "
       "accelerations:\n\n"
    << "| pose | 1 | εe01 | εe02 | εe03 | e12 | e13 | e23 | εω |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < z["control_poses"].size(); ++i) {
    r << "| S" << i;
    for (const Json& c : z["control_poses"][i]) r << " | " << f6(c.get<double>());
    r << " |\n";
  }
  r << "\n![" << name << " with zero end accelerations](figures/"
    << x["figure"].get<std::string>() << ")\n\n"
    << "*Figure: speed |v(t)| of the reference point and angular speed |Ω(t)| of " << name
    << " (the paper's motion, degree " << o["degree"].get<int>()
    << ") and of the same constraints with zero end accelerations (degree "
    << z["degree"].get<int>() << "), at " << x["t"].size()
    << " parameters (`results.json`, \"extensions\"; generated by `g4motion reproduce "
       "--figures`, `scripts/figures.py`).*\n";
  return r.str();
}

}  // namespace

std::string reproduction_report(const Json& results, const ReportData& data,
                                const std::string& examples_path) {
  std::ostringstream r;
  const Json& ex = results["examples"];
  r << "# Reproduction: Mullineux, Cripps & Cross (2018), Section 6\n\n"
    << "\"Bézier motions with end-constraints on speed\", *CAGD* 63 (2018) 135–148, "
       "doi:10.1016/j.cagd.2018.04.003.\n\n"
    << "Generated by `g4motion reproduce` from `" << examples_path
    << "` (inputs as reconstructed in `papers/mullineux2018/conventions.md`). Every number below is "
       "in "
       "`results.json`; nothing here is typed by hand. Each example is solved by `g4motion solve` "
       "(Theorem 5.1 at the ends, the mid pose by the interpolation layer). Poses are printed in "
       "the "
       "paper's order 1, εe01, εe02, εe03, e12, e13, e23, εω. Entries at round-off level (≲ "
       "1e-13), "
       "and the last digits of the full-precision numbers in `results.json`, depend on the "
       "pose-product kernel chosen at run time (here `"
    << instruction_set_name(best_instruction_set())
    << "`; `G4MOTION_ISA=generic` gives the portable scalar product); every other entry of this "
       "report is the same under every kernel.\n\n";

  // Summary.
  r << "## Summary\n\n"
    << "| | worst \\|printed − computed\\| control pose | exact v, Ω vs constraints | "
       "exact vs printed table | FD forward/backward | FD three-point | FD central |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (auto it = ex.begin(); it != ex.end(); ++it) {
    const Json& e = it.value();
    const Json& d = e["deviations_from_constraints"];
    r << "| " << it.key() << " | "
      << (e["worst_control_pose_difference"].is_null() ? std::string("not printed")
                                                       : f6(e["worst_control_pose_difference"]))
      << " | " << g3(d["exact"]["worst_v_Omega"]) << " | "
      << (e["worst_exact_vs_printed_table"].is_null() ? std::string("–")
                                                      : g3(e["worst_exact_vs_printed_table"]))
      << " | " << g3(d["forward_backward"]["worst_v_Omega"]) << " | "
      << g3(d["three_point"]["worst_v_Omega"]) << " | " << g3(d["central"]["worst_v_Omega"])
      << " |\n";
  }
  r << "\nDeviations are the largest absolute component difference of v and Ω at t = 0 and t = 1 "
       "from the constraints; finite differences use the paper's step h = 0.001 (Section 6 "
       "procedure: velocities of the body origin and of the points at unit distance along the body "
       "axes, Ω from the skew part of Ṙ Rᵀ).\n\n";

  for (auto it = ex.begin(); it != ex.end(); ++it) {
    const std::string& name = it.key();
    const Json& e = it.value();
    r << "## " << name << "\n\n";
    if (e["source"].is_string()) r << e["source"].get<std::string>() << ". ";
    r << "Degree " << e["degree"].get<int>() << ", reference point " << vg(e["reference_point"])
      << ".\n\n";
    const bool degrees = e.contains("angle_unit") && e["angle_unit"] == "deg";
    constexpr double kPi = 3.14159265358979323846;
    r << "### Inputs\n\n| t | r | axis (as given) | γ (" << (degrees ? "deg" : "rad")
      << ") | v | Ω |\n|---|---|---|---|---|---|\n";
    for (const Json& p : e["inputs"]) {
      r << "| " << fmt::format("{:g}", p["t"].get<double>()) << " | " << vg(p["position"]) << " | "
        << (p.contains("axis") ? vg(p["axis"]) : std::string("–")) << " | "
        << (p.contains("angle") ? fmt::format("{:.7f}", p["angle"].get<double>())
                                : std::string("–"))
        << " | " << (p.contains("velocity") ? vg(p["velocity"]) : std::string("–")) << " | "
        << (p.contains("angular_velocity") ? vg(p["angular_velocity"]) : std::string("–"))
        << " |\n";
    }
    r << "\n### Control poses\n\n";
    const bool printed = !e["printed_control_poses"].is_null();
    if (!printed)
      r << "The examples document gives no printed control poses for this example; the computed "
           "ones are:\n\n";
    r << "| pose | | 1 | εe01 | εe02 | εe03 | e12 | e13 | e23 | εω "
         "|\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < e["control_poses"].size(); ++i) {
      auto row = [&](const char* what, const Json& p, auto fmtf) {
        const std::string label = what[0] == 'c' ? fmt::format("S{}", i) : std::string();
        r << "| " << label << " | " << what;
        for (const Json& x : p) r << " | " << fmtf(x.get<double>());
        r << " |\n";
      };
      row("computed", e["control_poses"][i], f6);
      if (printed) {
        row("printed", e["printed_control_poses"][i], f3);
        row("difference", e["control_pose_differences"][i],
            [](double x) { return fmt::format("{:+.1e}", x + 0.0); });
      }
    }
    if (printed)
      r << "\nWorst |printed − computed|: **" << f6(e["worst_control_pose_difference"])
        << "** (a correct 3-decimal rounding differs by at most 0.0005).\n";
    r << "\n### Derived properties at the ends\n\n"
      << "r, a, γ are read from S(t) (identical for every scheme); v and Ω exactly (derivatives of "
         "S(t)) and by the Section 6 finite-difference procedure with h = 0.001.\n\n"
      << "| | quantity | constraint | exact | forward/backward | three-point | central | printed "
         "(paper) |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    for (const char* end : {"t0", "t1"}) {
      for (const char* q : {"r", "a", "gamma", "v", "Omega"}) {
        const bool gamma = std::string(q) == "gamma";
        // γ of results.json is in radians; shown in the example's unit (a printed table's γ is in
        // that unit already).
        auto cell = [&](const Json& x) {
          return x.is_array() ? v5(x) : f5(gamma && degrees ? x.get<double>() * 180 / kPi : x.get<double>());
        };
        auto printed_cell = [&](const Json& x) { return x.is_array() ? v5(x) : f5(x.get<double>()); };
        const bool rate = std::string(q) == "v" || std::string(q) == "Omega";
        r << "| " << end << " | "
          << (gamma ? (degrees ? "γ (deg)" : "γ")
              : std::string(q) == "Omega" ? "Ω"
                                          : q)
          << " | " << cell(e["constraints"][end][q]) << " | " << cell(e["derived"]["exact"][end][q])
          << " | " << (rate ? cell(e["derived"]["forward_backward"][end][q]) : "=") << " | "
          << (rate ? cell(e["derived"]["three_point"][end][q]) : "=") << " | "
          << (rate ? cell(e["derived"]["central"][end][q]) : "=") << " | "
          << (e["printed_table"].is_null() ? std::string("–") : printed_cell(e["printed_table"][end][q]))
          << " |\n";
      }
    }
    const Json& d = e["deviations_from_constraints"];
    r << "\nWorst deviation of v, Ω from the constraints: exact " << g3(d["exact"]["worst_v_Omega"])
      << ", forward/backward " << g3(d["forward_backward"]["worst_v_Omega"]) << ", three-point "
      << g3(d["three_point"]["worst_v_Omega"]) << ", central " << g3(d["central"]["worst_v_Omega"])
      << ". Exact r, a, γ vs the input poses: " << g3(d["exact_pose"]["worst_r_a_gamma"]) << ".";
    if (!e["worst_exact_vs_printed_table"].is_null())
      r << " Exact values vs the printed table: " << g3(e["worst_exact_vs_printed_table"])
        << " (the table has 5 decimals).";
    r << "\n\n### Bézier vs slerp vs matrix method (same control poses)\n\n"
      << "| method | \\|v − v_c\\| t=0 | \\|Ω − Ω_c\\| t=0 | \\|v − v_c\\| t=1 | \\|Ω − Ω_c\\| t=1 "
         "| "
         "worst pose error (position / rotation rad, at the constrained poses) | path length of "
         "the "
         "reference point | max distance from the Bézier path "
         "|\n|---|---|---|---|---|---|---|---|\n";
    const Json& c = e["comparison"];
    for (const char* m : {"bezier", "slerp", "matrix"}) {
      const Json& mm = c[m];
      double wp = 0, wr = 0;
      for (const Json& pe : mm["pose_errors"]) {
        wp = std::max(wp, pe["position_error"].get<double>());
        wr = std::max(wr, pe["rotation_error_rad"].get<double>());
      }
      r << "| " << m << " | " << g3(mm["end_errors"]["t0"]["v_error"]) << " | "
        << g3(mm["end_errors"]["t0"]["Omega_error"]) << " | "
        << g3(mm["end_errors"]["t1"]["v_error"]) << " | "
        << g3(mm["end_errors"]["t1"]["Omega_error"]) << " | " << g3(wp) << " / " << g3(wr) << " | "
        << f3(mm["path_length"]) << " | " << g3(mm["max_deviation_from_bezier"]) << " |\n";
    }
    r << method_table(e);
    r << "\n![" << name << "](figures/" << name << ".png)\n\n"
      << "*Figure: path of the reference point (Bézier, slerp, matrix method, Belta–Kumar and "
         "the Žefran–Kumar optimum) with the body frames "
         "of the Bézier motion at t = i/n and the control poses' frames (generated by "
         "`g4motion reproduce --figures`, `scripts/figures.py`).*\n\n";
  }

  // What does not reproduce: the finite differences (measured here, compared with the figures
  // conventions.md reports), then the notes of the examples document.
  r << energy_ratio_table(ex);
  r << "## What does not reproduce (and what had to be inferred)\n\n";
  bool any_table = false;
  for (auto it = ex.begin(); it != ex.end(); ++it)
    any_table = any_table || !it.value()["worst_exact_vs_printed_table"].is_null();
  if (any_table)
    r << "1. **\"Matched exactly\" by finite differences.** Section 6 says the tables were derived "
         "by finite differences with step 0.001 and that the constraints are matched exactly. No "
         "scheme with that step does. ";
  else
    r << "1. **Finite differences with h = 0.001** (the step of Section 6). ";
  r << "Measured worst deviations of v, Ω (largest component) from the "
       "constraints:\n\n| example | forward/backward | three-point one-sided | central | exact |\n"
       "|---|---|---|---|---|\n";
  bool agree = true, compared = false;
  double worst_table = 0;
  for (auto it = ex.begin(); it != ex.end(); ++it) {
    const Json& d = it.value()["deviations_from_constraints"];
    r << "| " << it.key() << " | " << g3(d["forward_backward"]["worst_v_Omega"]) << " | "
      << g3(d["three_point"]["worst_v_Omega"]) << " | " << g3(d["central"]["worst_v_Omega"])
      << " | " << g3(d["exact"]["worst_v_Omega"]) << " |\n";
    const auto errata = data.errata_fd_deviations.find(it.key());
    if (errata != data.errata_fd_deviations.end()) {
      for (const auto& [scheme, value] : errata->second) {
        compared = true;
        const double measured = d[scheme]["worst_v_Omega"].get<double>();
        if (std::abs(measured - value) > 0.1 * value) agree = false;
      }
    }
    if (!it.value()["worst_exact_vs_printed_table"].is_null())
      worst_table = std::max(worst_table, it.value()["worst_exact_vs_printed_table"].get<double>());
  }
  r << "\n   ";
  if (data.errata_fd_note)
    r << substitute_placeholders(*data.errata_fd_note, results, "/errata_fd_note") << " ";
  if (compared)
    r << (agree ? "**Our measurements agree** with every one of these to within 10% (they are the "
                  "same numbers to the precision quoted there). "
                : "**Our measurements do not all agree** with these (difference above 10% for at "
                  "least one entry; see the table). ");
  r << "The exact derivatives meet the constraints to rounding error";
  if (any_table)
    r << ", and the printed tables agree with the exact values to " << g3(worst_table)
      << (worst_table <= 5e-6 + 1e-12 ? " (within their 5-decimal rounding)" : "")
      << ", far closer than any h = 0.001 difference: the tables cannot be the output of the stated "
         "finite-difference procedure as described (or were rounded to the constraint values)";
  r << ".\n\n";
  for (std::size_t i = 0; i < data.notes.size(); ++i)
    r << i + 2 << ". "
      << substitute_placeholders(data.notes[i], results, "/report_notes/" + std::to_string(i))
      << "\n\n";

  r << "## The baselines\n\n"
    << "- **slerp**: `SlerpMotion` on the same control poses (the multiplicative de Casteljau "
       "tableau "
       "of Section 3, control poses normalized). It passes through the end poses but not the end "
       "velocities, and not through the mid pose.\n"
    << "- **matrix method**: the Bernstein-weighted sum of the 4×4 homogeneous matrices of the "
       "control "
       "poses, the 3×3 rotation block projected to the nearest rotation by the polar decomposition "
       "(SVD, R = U diag(1, 1, det UVᵀ) Vᵀ), the translation blended linearly. Its derivatives are "
       "exact "
       "(from Rᵀ A′ − A′ᵀ R = Ω_b P + P Ω_b); they were checked against central differences with "
       "h = 1e-5. This is a standard matrix-space construction, not the optimized matrix-metric "
       "motions of Belta & Kumar and Žefran & Kumar (the paper's [34], [33]; they are the "
       "comparison methods "
    << method_list([](const Method& m) { return m.has(MethodRole::paper_comparison); }, false)
    << ").\n"
    << "- **the comparison methods** (the tables \"Every comparison method\"): the methods of "
       "`g4motion compare`, each built from the example's constraints (not from the Bézier "
       "control poses): "
    << method_list([](const Method&) { return true; }, true)
    << ". The metrics are those of `g4motion compare` "
       "(README, \"Comparing methods\"); the timings it also reports are left out here so that "
       "the package is the same on every run.\n\n"
    << "Errors in the comparison tables are Euclidean norms; pose errors are the distance of the "
       "reference point and the rotation angle between the motion's and the constraint's pose at "
       "each "
       "constrained parameter.\n";
  if (results.contains("extensions") && results["extensions"].is_object())
    for (auto it = results["extensions"].begin(); it != results["extensions"].end(); ++it)
      if (it.key() == kZeroEndAccelerationKey)
        r << "\n" << zero_end_acceleration_section(it.value());
  return r.str();
}

}  // namespace g4motion::experiments
