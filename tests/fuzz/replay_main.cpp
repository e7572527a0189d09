// The replay main of the fuzz targets (tests/fuzz/): runs a target's LLVMFuzzerTestOneInput on
// every file of the directories (and on the files) given as arguments — the corpus
// tests/fuzz/corpus/TARGET — so that the normal test run, built with the project's usual compiler,
// keeps every input that ever found a bug fixed. A target reports a finding by aborting
// (fuzz_support.hpp), which fails the test. Exit status 0 when every input ran; 1 for a missing
// or empty directory or an unreadable file; 2 for no arguments.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include "fuzz_support.hpp"

namespace fs = std::filesystem;

namespace {

bool read_file(const fs::path& path, std::vector<std::uint8_t>& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

bool run_file(const fs::path& path) {
  std::vector<std::uint8_t> bytes;
  if (!read_file(path, bytes)) {
    std::fprintf(stderr, "fuzz replay: cannot read %s\n", path.string().c_str());
    return false;
  }
  // A copy of exactly the file's size, so that ASan sees a read past the end.
  LLVMFuzzerTestOneInput(bytes.empty() ? nullptr : bytes.data(), bytes.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE...\n", argv[0]);
    return 2;
  }
  std::size_t total = 0;
  for (int a = 1; a < argc; ++a) {
    const fs::path arg = argv[a];
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<fs::path> files;
      for (const auto& entry : fs::recursive_directory_iterator(arg, ec))
        if (entry.is_regular_file()) files.push_back(entry.path());
      if (ec) {
        std::fprintf(stderr, "fuzz replay: cannot list %s: %s\n", arg.string().c_str(),
                     ec.message().c_str());
        return 1;
      }
      if (files.empty()) {
        std::fprintf(stderr, "fuzz replay: %s has no inputs\n", arg.string().c_str());
        return 1;
      }
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        std::fprintf(stderr, "fuzz replay: %s\n", f.string().c_str());
        if (!run_file(f)) return 1;
      }
      total += files.size();
      std::printf("fuzz replay: ran %zu inputs from %s\n", files.size(), arg.string().c_str());
    } else if (fs::is_regular_file(arg, ec)) {
      if (!run_file(arg)) return 1;
      ++total;
      std::printf("fuzz replay: ran 1 input from %s\n", arg.string().c_str());
    } else {
      std::fprintf(stderr, "fuzz replay: %s is neither a directory nor a file\n",
                   arg.string().c_str());
      return 1;
    }
  }
  std::printf("fuzz replay: ran %zu inputs in all\n", total);
  return 0;
}
