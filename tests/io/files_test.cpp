// The one atomic writer (io/files.hpp): whole content or nothing, no temporary left behind, the old
// content kept on failure; reading errors as IoError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "g4motion/io/files.hpp"

namespace {

namespace fs = std::filesystem;
using g4motion::io::IoError;

class AtomicWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("g4motion_io_files_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AtomicWriter, WritesWholeAndReplaces) {
  const std::string path = (dir_ / "a.txt").string();
  g4motion::io::write_file_atomically(path, "first\n");
  EXPECT_EQ(g4motion::io::read_text_file(path), "first\n");
  const std::string big(1 << 20, 'x');
  g4motion::io::write_file_atomically(path, big);
  EXPECT_EQ(g4motion::io::read_text_file(path), big);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 1);  // no temporary file left
}

TEST_F(AtomicWriter, FailureLeavesTheOldContentAndNoTemporary) {
  const fs::path target = dir_ / "sub";
  fs::create_directories(target);  // a directory: the rename over it fails
  EXPECT_THROW(g4motion::io::write_file_atomically(target.string(), "x"), IoError);
  EXPECT_TRUE(fs::is_directory(target));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 0);
  EXPECT_THROW(g4motion::io::write_file_atomically((dir_ / "no/such/dir/f").string(), "x"),
               IoError);
  EXPECT_THROW(g4motion::io::read_text_file((dir_ / "missing").string()), IoError);
  std::istringstream in("all of it");
  EXPECT_EQ(g4motion::io::read_stream(in), "all of it");
}

}  // namespace
