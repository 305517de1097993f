#include "rope/sim/core/cli.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace rope::sim {

std::vector<double> parseDoubles(const std::string& text, const std::string& flag,
                                 std::size_t min_count, std::size_t max_count) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      throw InputError("", flag, text, "expected comma-separated numbers");
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used != item.size()) throw InputError("", flag, text, "expected comma-separated numbers");
    if (!std::isfinite(v)) throw InputError("", flag, text, "numbers must be finite");
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',') {
    throw InputError("", flag, text, "expected comma-separated numbers");
  }
  if (values.size() < min_count || values.size() > max_count) {
    const std::string want = min_count == max_count
                                 ? std::to_string(min_count)
                                 : std::to_string(min_count) + " to " + std::to_string(max_count);
    throw InputError("", flag, text, "expected " + want + " comma-separated numbers");
  }
  return values;
}

Eigen::Vector3d parseVec3(const std::string& text, const std::string& flag) {
  const auto v = parseDoubles(text, flag, 3, 3);
  return {v[0], v[1], v[2]};
}

void createOutputDir(const std::string& dir, const std::string& flag) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError("", flag, dir, "cannot create the directory");
  }
}

namespace {
thread_local const Activity* g_activity = nullptr;
thread_local std::string g_unwound;  // the innermost activity an exception left
}  // namespace

Activity::Activity(std::string what)
    : what_(std::move(what)), outer_(g_activity), uncaught_(std::uncaught_exceptions()) {
  g_activity = this;
  g_unwound.clear();
}

Activity::~Activity() {
  if (std::uncaught_exceptions() > uncaught_ && g_unwound.empty()) g_unwound = what_;
  g_activity = outer_;
}

std::string Activity::current() {
  if (g_activity != nullptr) return g_activity->what_;
  return g_unwound.empty() ? "running" : g_unwound;
}

std::string exitCodesHelp() {
  return "Exit codes: 0 done; 1 the job ran but failed (e.g. a flight with contact); 2 bad command "
         "line; 3 unreadable or invalid input file or value; 4 start in collision or outside the "
         "map; 5 goal in collision or outside the map; 6 no path before the deadline; 7 an output "
         "could not be written; 70 internal error.";
}

int runMain(const std::string& prog, const std::function<int()>& body,
            const FailureWriter& on_failure) {
  std::string message;
  int code = kExitInternal;
  try {
    const int done = body();
    // What went to stdout must have arrived too (a table piped to a full disk is a failed run).
    errno = 0;
    std::cout.flush();
    const bool flushed = std::fflush(stdout) == 0;
    const int err = errno;
    const bool out_ok = flushed && std::cout.good() && std::ferror(stdout) == 0;
    if (out_ok || done != 0) return done;
    // An earlier failed write's errno is gone; a full disk and a closed pipe are the usual causes.
    throw OutputError("standard output",
                      err != 0 ? std::string("write failed: ") + std::strerror(err)
                               : std::string("write failed (a full disk or a closed pipe)"));
  } catch (const InputError& e) {
    message = e.what();
    code = kExitBadInput;
  } catch (const JobFailure& e) {
    message = e.what();
    code = e.exit_code();
  } catch (const OutputError& e) {
    message = e.what();
    code = kExitOutput;
  } catch (const std::bad_alloc&) {
    message = "out of memory while " + Activity::current();
    code = kExitInternal;
  } catch (const std::exception& e) {
    message = e.what();
    code = kExitInternal;
  }
  std::cerr << prog << ": error: " << message << '\n';
  if (on_failure) {
    try {
      on_failure(message, code);
    } catch (const std::exception& e) {
      if (message != e.what()) std::cerr << prog << ": error: " << e.what() << '\n';
    }
  }
  return code;
}

Progress::Progress(std::string label, double total) : Progress(std::move(label), total, {}) {}

Progress::Progress(std::string label, double total, Sink sink)
    : label_(std::move(label)),
      total_(total > 0.0 ? total : 1.0),
      sink_(std::move(sink)),
      tty_(!sink_ && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

std::string durationText(double seconds) {
  const double s = std::max(0.0, seconds);
  char text[48];
  if (s < 99.5) {
    std::snprintf(text, sizeof text, "%.0f s", s);
  } else if (s < 99.5 * 60.0) {
    std::snprintf(text, sizeof text, "%.0f min", s / 60.0);
  } else {
    const long minutes = std::lround(s / 60.0);
    std::snprintf(text, sizeof text, "%ld h %02ld min", minutes / 60, minutes % 60);
  }
  return text;
}

void Progress::update(double done, const std::string& note) {
  if (finished_) return;
  const double raw = std::isfinite(done) ? std::clamp(done / total_, 0.0, 1.0) : 0.0;
  const double frac = std::max(raw, fraction_);  // forward only
  fraction_ = frac;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double left = frac >= 1.0 ? 0.0 : frac > 0.0 ? elapsed * (1.0 - frac) / frac : -1.0;
  // The pace of the first second says little: the estimate is shown from then on.
  const std::string left_text = left >= 0.0 && frac < 1.0 && elapsed >= 1.0
                                    ? ", about " + durationText(left) + " left"
                                    : std::string();
  char line[512];
  std::snprintf(line, sizeof line, "%s: %5.1f%% (%.1f s%s)%s%s", label_.c_str(), 100.0 * frac,
                elapsed, left_text.c_str(), note.empty() ? "" : " ", note.c_str());
  if (sink_) {
    sink_(ProgressReport{frac, elapsed, left, line});
  } else if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && frac < 1.0) return;
    last_draw_ = now;
    std::fprintf(stderr, "\r\033[K%s", line);
    std::fflush(stderr);
  } else {
    const int decile = static_cast<int>(frac * 10.0);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s\n", line);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace rope::sim
