#include "isolated_call.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <utility>

namespace rope::sim::detail {
namespace {

// Writes all of `data` to `fd`; false on an error (the reader went away).
bool writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

void closeFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// The child's side: stderr into the pipe, run, hand the bytes back, leave without running
// anything of the parent's (no atexit handlers, no static destructors, no leak check of a copy).
[[noreturn]] void runChild(const std::function<std::string()>& work, const std::array<int, 2>& out,
                           const std::array<int, 2>& err) {
  ::close(out[0]);
  ::close(err[0]);
  ::dup2(err[1], STDERR_FILENO);
  std::string bytes;
  try {
    bytes = work();
  } catch (...) {
    ::_exit(70);
  }
  const std::uint64_t size = bytes.size();
  const bool ok = writeAll(out[1], reinterpret_cast<const char*>(&size), sizeof size) &&
                  writeAll(out[1], bytes.data(), bytes.size());
  ::_exit(ok ? 0 : 71);
}

// The parent's side: drains both pipes (the child blocks on a full pipe otherwise) until both
// close or the time runs out, then closes them. True when the time ran out.
bool drain(int& out_fd, int& err_fd, double timeout_s, std::string& raw, std::string& errors) {
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::milliseconds(static_cast<long long>(std::clamp(timeout_s, 0.001, 1e7) * 1e3));
  bool timed_out = false;
  std::array<char, 1 << 16> buf{};
  while (out_fd >= 0 || err_fd >= 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    std::array<pollfd, 2> fds{pollfd{out_fd, POLLIN, 0}, pollfd{err_fd, POLLIN, 0}};
    const int ready =
        ::poll(fds.data(), fds.size(), static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    for (std::size_t k = 0; k < 2; ++k) {
      int& fd = k == 0 ? out_fd : err_fd;
      if (fd < 0 || fds[k].revents == 0) continue;
      const ssize_t n = ::read(fd, buf.data(), buf.size());
      if (n > 0) {
        std::string& sink = k == 0 ? raw : errors;
        sink.append(buf.data(), static_cast<std::size_t>(n));
        // Keep only the end of what the child says on stderr.
        if (k == 1 && errors.size() > (1U << 16)) errors.erase(0, errors.size() - (1U << 15));
      } else if (n == 0 || errno != EINTR) {
        closeFd(fd);
      }
    }
  }
  closeFd(out_fd);
  closeFd(err_fd);
  return timed_out;
}

// The last non-empty line of what the child wrote to stderr, at most 300 characters.
std::string lastLine(std::string errors) {
  while (!errors.empty() && (errors.back() == '\n' || errors.back() == '\r')) errors.pop_back();
  const auto nl = errors.find_last_of('\n');
  std::string tail = nl == std::string::npos ? errors : errors.substr(nl + 1);
  if (tail.size() > 300) tail.resize(300);
  return tail;
}

// The outcome, from how the child ended and what it wrote to its output pipe.
void judgeChild(bool timed_out, int status, std::string raw, IsolatedResult& result) {
  if (timed_out) {
    result.status = IsolatedResult::Status::kTimeout;
  } else if (WIFSIGNALED(status)) {
    result.status = IsolatedResult::Status::kSignal;
    result.signal = WTERMSIG(status);
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || raw.size() < sizeof(std::uint64_t)) {
    result.status = IsolatedResult::Status::kExit;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  } else {
    std::uint64_t size = 0;
    std::memcpy(&size, raw.data(), sizeof size);
    if (size != raw.size() - sizeof size) {
      result.status = IsolatedResult::Status::kExit;
      result.exit_code = 71;
    } else {
      result.status = IsolatedResult::Status::kDone;
      raw.erase(0, sizeof size);
      result.output = std::move(raw);
    }
  }
}

}  // namespace

IsolatedResult runIsolated(const std::function<std::string()>& work, double timeout_s) {
  IsolatedResult result;
  std::array<int, 2> out{-1, -1};
  std::array<int, 2> err{-1, -1};
  if (::pipe2(out.data(), O_CLOEXEC) != 0) return result;
  if (::pipe2(err.data(), O_CLOEXEC) != 0) {
    closeFd(out[0]);
    closeFd(out[1]);
    return result;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int* fd : {&out[0], &out[1], &err[0], &err[1]}) closeFd(*fd);
    return result;
  }
  if (pid == 0) runChild(work, out, err);
  closeFd(out[1]);
  closeFd(err[1]);
  std::string raw;
  std::string errors;
  const bool timed_out = drain(out[0], err[0], timeout_s, raw, errors);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  result.stderr_tail = lastLine(std::move(errors));
  judgeChild(timed_out, status, std::move(raw), result);
  return result;
}

}  // namespace rope::sim::detail
