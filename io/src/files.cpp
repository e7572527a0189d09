#include "g4motion/io/files.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

namespace g4motion::io {

namespace {

std::string mebibytes(std::size_t bytes) {
  return bytes % (std::size_t{1} << 20) == 0 ? std::to_string(bytes >> 20) + " MiB"
                                             : std::to_string(bytes) + " bytes";
}

InputError too_large(const std::string& name, const std::string& size, std::size_t max_bytes) {
  return InputError("", name + " is " + size + ", more than the limit of " + mebibytes(max_bytes) +
                            " for one input");
}

// At most max_bytes of `in` (an InputError past that, before reading more).
std::string read_limited(std::istream& in, const std::string& name, std::size_t max_bytes) {
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes) throw too_large(name, "larger", max_bytes);
    text.append(chunk, got);
    if (in.eof()) break;
  }
  if (in.bad()) throw IoError("cannot read " + name);
  return text;
}

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // A regular file says its size: refuse a large one before reading it.
  if (fs::is_regular_file(path, ec)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes)
      throw too_large("'" + path + "'", std::to_string(size) + " bytes", max_bytes);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path + "'");
  return read_limited(in, "'" + path + "'", max_bytes);
}

std::string read_stream(std::istream& in, const std::string& name, std::size_t max_bytes) {
  return read_limited(in, name, max_bytes);
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  // A device or pipe (/dev/null, /dev/stdout, a FIFO) is written directly: renaming a file over it
  // would replace it.
  std::error_code ec;
  const auto status = std::filesystem::status(path_, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
      !std::filesystem::is_directory(status)) {
    direct_ = true;
    out_.open(path_, std::ios::binary);
    if (!out_) throw IoError("cannot write '" + path_ + "'");
    return;
  }
  std::filesystem::path tmp(path_);
  tmp += ".tmp." + std::to_string(::getpid());
  temp_ = tmp.string();
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw IoError("cannot write '" + temp_ + "'");
}

AtomicFile::~AtomicFile() {
  if (committed_ || direct_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temp_, ignored);
}

void AtomicFile::commit() {
  out_.flush();
  if (direct_) {
    committed_ = true;
    if (!out_) throw IoError("cannot write '" + path_ + "'");
    return;
  }
  const bool written = static_cast<bool>(out_);
  out_.close();
  std::error_code ec;
  if (!written || out_.fail()) {
    std::filesystem::remove(temp_, ec);
    committed_ = true;  // nothing left to remove
    throw IoError("cannot write '" + temp_ + "'");
  }
  std::filesystem::rename(temp_, path_, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
    committed_ = true;
    throw IoError("cannot rename to '" + path_ + "': " + ec.message());
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

}  // namespace g4motion::io

// ---- StagedDirectory -----------------------------------------------------------------------

namespace g4motion::io {

namespace {
std::string random_suffix() {
  std::random_device rd;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x%08x", static_cast<unsigned>(rd()),
                static_cast<unsigned>(rd()));
  return buf;
}
}  // namespace

StagedDirectory::StagedDirectory(const std::string& dir, const std::string& prefix) : dir_(dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path d(dir);
  created_dir_ = !fs::exists(d, ec);
  fs::create_directories(d, ec);
  if (ec || !fs::is_directory(d)) {
    if (created_dir_) fs::remove_all(d, ec);
    throw IoError("cannot create the output directory '" + dir + "'");
  }
  stage_ = (d / (prefix + random_suffix())).string();
  fs::create_directories(stage_, ec);
  if (ec) {
    const std::string message = "cannot create '" + stage_ + "': " + ec.message();
    abandon();
    throw IoError(message);
  }
}

StagedDirectory::~StagedDirectory() {
  if (!done_) abandon();
}

std::string StagedDirectory::staged_path(const std::string& relative) const {
  return (std::filesystem::path(stage_) / relative).string();
}

std::string StagedDirectory::final_path(const std::string& relative) const {
  return (std::filesystem::path(dir_) / relative).string();
}

void StagedDirectory::create_directory(const std::string& relative) {
  std::error_code ec;
  std::filesystem::create_directories(staged_path(relative), ec);
  if (ec) throw IoError("cannot create '" + staged_path(relative) + "': " + ec.message());
}

void StagedDirectory::write(const std::string& relative, const std::string& content) {
  const std::string p = staged_path(relative);
  std::ofstream out(p, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw IoError("cannot write '" + p + "'");
}

void StagedDirectory::commit(const std::vector<std::string>& relatives) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const std::string& rel : relatives) {
    const fs::path target(final_path(rel));
    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
    fs::rename(staged_path(rel), target, ec);
    if (ec) {
      const std::string message =
          "cannot move " + target.filename().string() + " into '" +
          (target.has_parent_path() ? target.parent_path().string() : dir_) + "'";
      abandon();
      throw IoError(message);
    }
  }
  fs::remove_all(stage_, ec);
  done_ = true;
}

void StagedDirectory::abandon() noexcept {
  std::error_code ec;
  if (!stage_.empty()) std::filesystem::remove_all(stage_, ec);
  if (created_dir_) std::filesystem::remove_all(dir_, ec);
  done_ = true;
}

}  // namespace g4motion::io
