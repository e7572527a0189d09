// g4motion sample MOTION.json (--t t1,t2,... | --n N) [--point x,y,z] [--json | --csv FILE]:
// evaluates a motion file (io/motion_file.hpp) at parameters and reports, for each, t, the pose S(t)
// as evaluated, the position, velocity and acceleration of the reference point (or of --point, in
// body coordinates), the axis and angle of the rotation and the world-frame angular velocity and
// angular acceleration — all from exact derivatives (io/samples.hpp).
//
// Exit status: 0 ok; 1 I/O error; 2 invalid input (the message names the field or argument, or the
// parameter t where the norm S̄(t)S(t) degenerates). Nothing is printed or written unless every
// sample succeeds; the samples are streamed in constant memory (io::write_samples), --csv through
// a temporary file renamed into place at the end.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "command.hpp"
#include "g4motion/io/files.hpp"
#include "g4motion/io/limits.hpp"
#include "g4motion/io/samples.hpp"

namespace g4motion::cli {

namespace {

constexpr const char* kSampleUsage =
    "usage: g4motion sample MOTION.json (--t t1,t2,... | --n N) [--point x,y,z] [--json | --csv FILE]\n"
    "  Evaluate a motion file at the parameters --t, or at N equally spaced parameters over its\n"
    "  domain (--n), and print t, pose (8 coefficients 1, εe01, εe02, εe03, e12, e13, e23, εω), position,\n"
    "  velocity and acceleration of the reference point (or of --point, body coordinates), axis, angle,\n"
    "  and the world angular velocity and angular acceleration, from exact derivatives (per unit\n"
    "  parameter and per unit parameter squared). MOTION.json '-' reads standard input.\n"
    "  --json prints a JSON array; --csv FILE writes one row per sample to FILE.\n"
    "exit status: 0 ok, 1 I/O error, 2 invalid input (the message names the field)\n";

struct UsageError {
  std::string message;
};

double parse_number(const std::string& s, const std::string& what) {
  if (s.empty()) throw UsageError{what + ": empty number"};
  const char* b = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(b, &end);
  if (end == b || *end != '\0') throw UsageError{what + ": '" + s + "' is not a number"};
  if (!std::isfinite(x) || errno == ERANGE) throw UsageError{what + ": '" + s + "' is not a finite number"};
  return x;
}

std::vector<double> parse_list(const std::string& s, const std::string& what) {
  std::vector<double> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = s.find(',', start);
    out.push_back(parse_number(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start),
                               what + " (item " + std::to_string(out.size() + 1) + ")"));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

long long parse_count(const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE) throw UsageError{"--n: '" + v + "' is not an integer"};
  if (n < 1 || n > io::limits::kMaxSamples)
    throw UsageError{"--n: must be between 1 and " + std::to_string(io::limits::kMaxSamples)};
  return n;
}

}  // namespace

int run_sample(const Args& args, std::ostream& out, std::ostream& err) {
  Command cmd("sample", kSampleUsage);
  std::vector<std::string> paths;
  std::optional<std::string> t_list, n_text, point_text, csv;
  bool json = false;
  CLI::App& app = cmd.app();
  app.add_option("MOTION.json", paths);
  app.add_option("--t", t_list);
  app.add_option("--n", n_text);
  app.add_option("--point", point_text);
  app.add_flag("--json", json);
  app.add_option("--csv", csv);
  if (const auto status = cmd.parse(args, out, err)) return *status;

  std::vector<double> ts;
  long long n = 0;
  Vector3<double> point;
  io::MotionFile file;
  const std::string path = paths.empty() ? std::string() : paths.front();
  try {
    if (paths.empty()) throw UsageError{"MOTION.json: missing"};
    if (paths.size() > 1) throw UsageError{"unexpected argument '" + paths[1] + "' (one MOTION.json only)"};
    if (t_list.has_value() == n_text.has_value()) throw UsageError{"give exactly one of --t and --n"};
    if (t_list) ts = parse_list(*t_list, "--t");
    if (static_cast<long long>(ts.size()) > io::limits::kMaxSamples)
      throw UsageError{"--t: more than " + std::to_string(io::limits::kMaxSamples) + " parameters"};
    if (n_text) n = parse_count(*n_text);
    std::optional<Vector3<double>> p;
    if (point_text) {
      const auto v = parse_list(*point_text, "--point");
      if (v.size() != 3) throw UsageError{"--point: expected 3 numbers x,y,z"};
      p = Vector3<double>(v[0], v[1], v[2]);
    }
    if (csv && csv->empty()) throw UsageError{"--csv: empty file name"};
    if (json && csv) throw UsageError{"--json and --csv: give at most one"};
    try {
      file = io::parse_motion_file_text(path == "-" ? io::read_stream(std::cin) : io::read_text_file(path));
    } catch (const io::InputError& e) {
      return cmd.fail(e, err, path);
    } catch (const io::IoError& e) {
      return cmd.fail(e, err);
    }
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (ts[i] < file.t0 || ts[i] > file.t1) {
        err << "g4motion sample: --t (item " << i + 1 << "): " << fmt::format("{}", ts[i]) << " is outside the domain ["
            << fmt::format("{}", file.t0) << ", " << fmt::format("{}", file.t1) << "] of " << path << '\n';
        return 2;
      }
    point = p.value_or(file.reference_point);
  } catch (const UsageError& e) {
    return cmd.usage_error(e.message, err);
  }

  // The samples are written as they are computed (constant memory): to the --csv file through a
  // temporary file that only a complete run renames into place; to standard output only after a
  // first pass has checked that every sample can be computed.
  const io::SampleParameters parameters = n_text ? io::SampleParameters::uniform(file.t0, file.t1, n)
                                                 : io::SampleParameters::list(std::move(ts));
  try {
    const AnyMotion motion = io::make_motion(file);
    if (csv) {
      io::AtomicFile target(*csv);
      io::write_samples(target.stream(), io::SampleFormat::csv, motion, parameters, point);
      target.commit();
    } else {
      io::check_samples(motion, parameters, point);
      io::write_samples(out, json ? io::SampleFormat::json : io::SampleFormat::text, motion, parameters, point);
    }
  } catch (const io::IoError& e) {
    if (!csv) {
      err << "g4motion sample: cannot write standard output\n";
      return 1;
    }
    return cmd.fail(e, err, "--csv");
  } catch (const io::Error& e) {
    return cmd.fail(e, err, path);
  }
  return 0;
}

}  // namespace g4motion::cli
