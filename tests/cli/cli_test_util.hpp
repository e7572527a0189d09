// Shared scaffolding of the command-line tests: where the sources are, running a subcommand
// in-process, and a fixture with a fresh temporary directory per test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"

namespace g4motion::cli::test {

/// The repository root: $G4MOTION_SOURCE_DIR (set by CTest), else derived from this file's path.
inline std::string source_dir() {
  if (const char* dir = std::getenv("G4MOTION_SOURCE_DIR")) return dir;
  const std::string f = __FILE__;
  return f.substr(0, f.rfind("/tests/"));
}

inline std::string examples_path() { return source_dir() + "/papers/mullineux2018/examples.json"; }

/// The whole content of the file at `p` ("" if it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The lines of `text`, without their newlines.
inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

struct CommandResult {
  int status;
  std::string out, err;
};

/// Runs a subcommand (run_calc, run_sample, ...) in-process and captures both streams.
template <class Command>
CommandResult run_command(Command command, const Args& args) {
  std::ostringstream out, err;
  const int status = command(args, out, err);
  return {status, out.str(), err.str()};
}

/// A fixture owning an empty directory, unique per process and test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("g4motion_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  /// Writes `text` to dir_/name and returns the path.
  std::string write_file(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::filesystem::path dir_;
};

}  // namespace g4motion::cli::test
