// The shared bad-spec suite (tests/bad_specs/cases.json) through `g4motion solve`: every case gets
// its exit status, a message "g4motion solve: <file>: <pointer>: <message>" with the case's pointer
// and text, nothing on standard output, and no output file. The library call behind the command
// (io::parse_spec_text, io::parse_spec, app::solve) throws the io error class the case names — the
// class the Python module raises for it (python/tests/test_bad_specs.py runs the same cases).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli/cli_test_util.hpp"
#include "commands.hpp"
#include "g4motion/app/solve.hpp"
#include "g4motion/io/errors.hpp"
#include "g4motion/io/spec.hpp"

namespace {

using nlohmann::json;
namespace io = g4motion::io;

json bad_specs() {
  std::ifstream in(g4motion::cli::test::source_dir() + "/tests/bad_specs/cases.json");
  return json::parse(in)["cases"];
}

std::string text_of(const json& c) {
  return c.contains("text") ? c["text"].get<std::string>() : c["spec"].dump();
}

// The most derived io error class of e, as the Python module names its exception.
std::string class_of(const io::InputError& e) {
  if (dynamic_cast<const io::InfeasibleEndError*>(&e)) return "InfeasibleEndError";
  if (dynamic_cast<const io::UnmetConstraintError*>(&e)) return "UnmetConstraintError";
  return "InputError";
}

class BadSpecs : public g4motion::cli::test::TempDirTest {};

TEST_F(BadSpecs, TheSuiteCoversEveryErrorKind) {
  const json cases = bad_specs();
  EXPECT_GE(cases.size(), 25u);
  std::set<std::string> kinds, names, classes;
  for (const json& c : cases) {
    kinds.insert(c["kind"].get<std::string>());
    EXPECT_TRUE(names.insert(c["name"].get<std::string>()).second)
        << "case name twice: " << c["name"];
    classes.insert(c["class"].get<std::string>());
    EXPECT_EQ(c["status"].get<int>(), c["class"] == "InputError" ? 2 : 3) << c["name"];
  }
  for (const char* k :
       {"syntax", "types", "ranges", "duplicate keys", "missing fields", "degree too small",
        "infeasible |Omega| (Bezier)", "infeasible |Omega| (B-spline)", "infeasible accelerations",
        "accelerations without velocities", "interior acceleration on a B-spline",
        "B-spline end velocities", "knots"})
    EXPECT_TRUE(kinds.contains(k)) << "no case of kind " << k;
  EXPECT_EQ(classes,
            (std::set<std::string>{"InputError", "UnmetConstraintError", "InfeasibleEndError"}));
}

TEST_F(BadSpecs, TheCommandLineReportsEachAtItsPointerWithItsStatus) {
  for (const json& c : bad_specs()) {
    const std::string name = c["name"].get<std::string>();
    const std::string pointer = c["pointer"].get<std::string>();
    const std::string spec = write_file(name + ".json", text_of(c));
    const std::string out = (dir_ / (name + ".motion.json")).string();
    const auto r = g4motion::cli::test::run_command(g4motion::cli::run_solve, {spec, "-o", out});
    EXPECT_EQ(r.status, c["status"].get<int>()) << name << ": " << r.err;
    const std::string located = "g4motion solve: " + spec + ": " +
                                (pointer.empty() ? std::string("(document)") : pointer) + ": ";
    EXPECT_EQ(r.err.rfind(located, 0), 0u) << name << ": " << r.err;
    EXPECT_NE(r.err.find(c["message"].get<std::string>()), std::string::npos)
        << name << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << name << ": one line: " << r.err;
    EXPECT_TRUE(r.out.empty()) << name;
    EXPECT_FALSE(std::filesystem::exists(out)) << name << ": an output file was written";
  }
}

TEST_F(BadSpecs, TheLibraryThrowsTheClassOfEach) {
  for (const json& c : bad_specs()) {
    const std::string name = c["name"].get<std::string>();
    try {
      (void)g4motion::app::solve(io::parse_spec(io::parse_spec_text(text_of(c))));
      ADD_FAILURE() << name << ": accepted";
    } catch (const io::InputError& e) {
      EXPECT_EQ(class_of(e), c["class"].get<std::string>()) << name << ": " << e.what();
      EXPECT_EQ(e.pointer(), c["pointer"].get<std::string>()) << name << ": " << e.what();
      EXPECT_EQ(io::exit_status(e), c["status"].get<int>()) << name;
      if (const auto* f = dynamic_cast<const io::InfeasibleEndError*>(&e)) {
        if (c["degree"].is_null())
          EXPECT_FALSE(f->degree().has_value()) << name << ": degree " << *f->degree();
        else
          EXPECT_EQ(f->degree(), std::optional<int>(c["degree"].get<int>())) << name;
      }
    }
  }
}

}  // namespace
