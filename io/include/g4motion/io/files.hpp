// Reading and writing whole files. Every writer of g4motion goes through write_file_atomically, so
// a reader never sees a partial file: the content goes to a temporary file in the same directory,
// which is then renamed over the target.
#pragma once

#include <cstddef>
#include <fstream>
#include <istream>
#include <string>
#include <vector>

#include "g4motion/io/errors.hpp"
#include "g4motion/io/limits.hpp"

namespace g4motion::io {

/// The whole content of `path`; IoError("cannot open '<path>'") or ("cannot read '<path>'");
/// InputError (status 2) for content over max_bytes, refused before it is read (limits.hpp).
std::string read_text_file(const std::string& path, std::size_t max_bytes = limits::kMaxInputBytes);
/// The whole content of a stream (standard input); IoError on a read error, InputError past
/// max_bytes (reading stops there).
std::string read_stream(std::istream& in, const std::string& name = "standard input",
                        std::size_t max_bytes = limits::kMaxInputBytes);

/// A file written whole or not at all, streamed: what goes to stream() lands in a temporary file
/// beside PATH (PATH.tmp.<pid>), and commit() renames it over PATH. Without commit() (an exception
/// on the way) the destructor removes the temporary file, and PATH keeps its previous content, if
/// any. IoError if the temporary file cannot be created, or from commit() if writing or renaming
/// failed (the temporary file is removed then too). A PATH that exists and is neither a regular
/// file nor a directory (/dev/null, /dev/stdout, a FIFO) is written directly, not replaced. Not
/// copyable.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ostream& stream() { return out_; }
  void commit();

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
  bool direct_ = false;  ///< PATH is a device or pipe, written directly (nothing to rename)
};

/// Writes `content` to `path` whole (an AtomicFile); IoError on failure, leaving no temporary file
/// behind and the previous content of `path`, if any, in place.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace g4motion::io

// ---- a directory written all or nothing ------------------------------------------------------

namespace g4motion::io {

/// Files written into a directory all or nothing: everything goes to a private staging directory
/// DIR/<prefix><random> first, and commit() renames the files into DIR only when all of them were
/// written. A DIR that did not exist is created, and removed again if the writing does not
/// complete; the staging directory is removed in every case (by the destructor at the latest).
/// Not copyable. Every failure is an IoError.
class StagedDirectory {
 public:
  /// Creates DIR (with its parents, if missing) and the staging directory inside it; IoError
  /// ("cannot create the output directory '<dir>'") on failure.
  StagedDirectory(const std::string& dir, const std::string& prefix);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::string& dir() const { return dir_; }
  /// The staging path of `relative` (a path relative to DIR, e.g. "figures/a.png").
  std::string staged_path(const std::string& relative) const;
  /// DIR/relative: where commit() puts it.
  std::string final_path(const std::string& relative) const;
  /// Creates the directory `relative` inside the staging directory.
  void create_directory(const std::string& relative);
  /// Writes `content` to the staged `relative` (its directory must exist).
  void write(const std::string& relative, const std::string& content);
  /// Renames each staged file of `relatives`, in order, to DIR/relative (creating its directory),
  /// then removes the staging directory. On failure (IoError "cannot move <name> into '<dir>'")
  /// the staging directory is removed as by abandon(); files already moved stay.
  void commit(const std::vector<std::string>& relatives);
  /// Removes the staging directory, and DIR if this object created it (nothing is committed).
  void abandon() noexcept;

 private:
  std::string dir_, stage_;
  bool created_dir_ = false;
  bool done_ = false;
};

}  // namespace g4motion::io
