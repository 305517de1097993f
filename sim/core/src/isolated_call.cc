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
  if (pid == 0) {
    // Child: stderr into the pipe, run, hand the bytes back, leave without running anything of
    // the parent's (no atexit handlers, no static destructors, no leak check of a copy).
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

  // Parent: drain both pipes (the child blocks on a full pipe otherwise) until both close or the
  // time runs out.
  closeFd(out[1]);
  closeFd(err[1]);
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::milliseconds(static_cast<long long>(std::clamp(timeout_s, 0.001, 1e7) * 1e3));
  std::string raw;
  std::string errors;
  bool timed_out = false;
  std::array<char, 1 << 16> buf{};
  while (out[0] >= 0 || err[0] >= 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    std::array<pollfd, 2> fds{pollfd{out[0], POLLIN, 0}, pollfd{err[0], POLLIN, 0}};
    const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    for (std::size_t k = 0; k < 2; ++k) {
      int& fd = k == 0 ? out[0] : err[0];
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
  closeFd(out[0]);
  closeFd(err[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }

  // The last non-empty line of stderr.
  while (!errors.empty() && (errors.back() == '\n' || errors.back() == '\r')) errors.pop_back();
  const auto nl = errors.find_last_of('\n');
  result.stderr_tail = nl == std::string::npos ? errors : errors.substr(nl + 1);
  if (result.stderr_tail.size() > 300) result.stderr_tail.resize(300);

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
  return result;
}

}  // namespace rope::sim::detail
