#pragma once
/// @file
/// Output files written whole or not at all: every rope_* output goes through AtomicFile.
///
/// The bytes go to a temporary file in the folder of the output (so the final rename is atomic on
/// the same file system); the stream state is checked after writing, after the flush and after the
/// close; only then is the temporary renamed over the output. A failure at any step removes the
/// temporary, leaves no (partial) output, and throws OutputError naming the file and the reason
/// (e.g. "No space left on device").
///
/// A symlink is followed: the file it points to is replaced. When the output is not a regular file
/// (a device such as /dev/stdout or /dev/full, a FIFO), it cannot be replaced atomically: the bytes
/// are written straight into it, every step checked all the same.

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace rope::sim {

/// A failed write of an output file (disk full, folder gone, permission denied, ...).
/// what() reads "<file>: <problem>". Binaries exit with kExitFailure on it (see cli.h).
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string file, const std::string& problem);
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// One output file being written. Not copyable; the destructor removes an uncommitted temporary.
class AtomicFile {
 public:
  /// Opens the temporary for `path` (binary mode).
  /// @throws OutputError when the temporary cannot be created.
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  /// The stream to write into (the temporary). Do not close it.
  [[nodiscard]] std::ostream& stream() { return out_; }
  /// Where the temporary lives, for libraries that write by file name (PCL, libpng): call
  /// closeStream() first, let them write there, then commit().
  [[nodiscard]] const std::string& tempPath() const { return temp_; }
  /// Closes the stream so that a library may write the temporary by its name.
  void closeStream();
  /// Checks and closes the stream, then renames the temporary over the output (or, for a special
  /// file, copies it there with every write checked).
  /// @throws OutputError on any failure; the output is then left as it was before (or removed).
  void commit();
  /// The final output path as given.
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;    // as given
  std::string target_;  // symlinks resolved
  std::string temp_;
  bool special_ = false;  // target exists and is not a regular file
  bool committed_ = false;
  std::ofstream out_;
};

/// Writes `path` whole or not at all with `write` filling the stream.
/// @throws OutputError on a failed write; whatever `write` throws is passed on (no output left).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Writes `path` whole or not at all through a library that writes by file name: `write` gets the
/// temporary's name and must throw (or return false) when it fails.
/// @throws OutputError when `write` returns false or the result cannot be put in place.
void writeFileAtomicallyByName(const std::string& path,
                               const std::function<bool(const std::string& temp_path)>& write);

/// Removes the outputs `names` of an earlier run from `dir` (those this run would replace), so
/// that a run that fails leaves no stale file from before. Missing files are fine.
/// @throws OutputError when one exists and cannot be removed.
void removeStaleOutputs(const std::filesystem::path& dir, std::initializer_list<const char*> names);

}  // namespace rope::sim
