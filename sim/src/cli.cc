#include "rope/sim/cli.h"

#include "rope/sim/errors.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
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

int runMain(const std::string& prog, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << prog << ": error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << prog << ": error: " << e.what() << '\n';
    return kExitInternal;
  }
}

Progress::Progress(std::string label, double total)
    : label_(std::move(label)),
      total_(total > 0.0 ? total : 1.0),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::update(double done, const std::string& note) {
  if (finished_) return;
  const double frac = std::clamp(done / total_, 0.0, 1.0);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  char line[256];
  std::snprintf(line, sizeof line, "%s: %5.1f%% (%.1f s)%s%s", label_.c_str(), 100.0 * frac,
                elapsed, note.empty() ? "" : " ", note.c_str());
  if (tty_) {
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
