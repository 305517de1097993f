#include "rope/sim/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace rope::sim {
namespace {

namespace fs = std::filesystem;

std::string lastError(const char* what) {
  const int e = errno;
  std::string text(what);
  if (e != 0) {
    text.append(": ");
    text.append(std::strerror(e));
  }
  return text;
}

std::string tempName(const fs::path& dir, const fs::path& name) {
  static std::atomic<unsigned> counter{0};
  // Built by append: g++ 12 flags "." + std::string with a false -Wrestrict.
  std::string file(1, '.');
  file.append(name.filename().string());
  file.append(".tmp.");
  file.append(std::to_string(::getpid()));
  file.push_back('.');
  file.append(std::to_string(counter++));
  return (dir / file).string();
}

}  // namespace

OutputError::OutputError(std::string file, const std::string& problem)
    : std::runtime_error(file + ": " + problem), file_(std::move(file)) {}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw OutputError(path_, "empty output file name");
  std::error_code ec;
  fs::path target = path_;
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    target = fs::weakly_canonical(target, ec);
    if (ec) throw OutputError(path_, "cannot resolve the symlink: " + ec.message());
  }
  target_ = target.string();
  const fs::file_status st = fs::status(target, ec);
  if (fs::is_directory(st)) throw OutputError(path_, "is a directory, not a file");
  special_ = fs::exists(st) && !fs::is_regular_file(st);
  // The temporary sits next to the output so that the rename stays on one file system; for a
  // special file (a device, a FIFO) there is nothing to rename over and the system's temporary
  // folder holds it.
  fs::path dir = special_ ? fs::temp_directory_path(ec) : target.parent_path();
  if (dir.empty()) dir = ".";
  temp_ = tempName(dir, target.filename());
  errno = 0;
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw OutputError(path_, lastError("cannot create a temporary file in the folder"));
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (out_.is_open()) out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void AtomicFile::closeStream() {
  if (!out_.is_open()) return;
  errno = 0;
  out_.close();
  if (!out_) throw OutputError(path_, lastError("write failed"));
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit: committed twice");
  if (out_.is_open()) {
    errno = 0;
    out_.flush();
    if (!out_) throw OutputError(path_, lastError("write failed"));
    out_.close();
    if (!out_) throw OutputError(path_, lastError("write failed on close"));
  }
  std::error_code ec;
  if (!fs::is_regular_file(temp_, ec)) throw OutputError(path_, "the output was not written");
  if (special_) {
    std::ifstream in(temp_, std::ios::binary);
    errno = 0;
    std::ofstream dev(target_, std::ios::binary);
    if (!dev) throw OutputError(path_, lastError("cannot open for writing"));
    dev << in.rdbuf();
    dev.flush();
    if (!dev || in.bad()) throw OutputError(path_, lastError("write failed"));
    dev.close();
    if (!dev) throw OutputError(path_, lastError("write failed on close"));
    fs::remove(temp_, ec);
  } else {
    fs::rename(temp_, target_, ec);
    if (ec) throw OutputError(path_, "cannot move the finished file into place: " + ec.message());
  }
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  write(file.stream());
  file.commit();
}

void writeFileAtomicallyByName(const std::string& path,
                               const std::function<bool(const std::string& temp_path)>& write) {
  AtomicFile file(path);
  file.closeStream();
  if (!write(file.tempPath())) throw OutputError(path, "write failed");
  file.commit();
}

void removeStaleOutputs(const fs::path& dir, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const fs::path p = dir / name;
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(p, ec);
    // A symlink or a device stays: it is where the user wants the output to go.
    if (!fs::is_regular_file(st)) continue;
    fs::remove(p, ec);
    if (ec)
      throw OutputError(p.string(), "cannot remove the output of an earlier run: " + ec.message());
  }
}

}  // namespace rope::sim
