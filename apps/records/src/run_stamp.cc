#include "rope/records/run_stamp.h"

#include <unistd.h>

#include <array>
#include <chrono>
#include <ctime>
#include <fstream>
#include <thread>

namespace rope::sim {

std::string shellQuote(const std::string& arg) {
  static const std::string safe =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./=:,+-@%";
  if (!arg.empty() && arg.find_first_not_of(safe) == std::string::npos) return arg;
  std::string out = "'";
  for (const char c : arg) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string hostName() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0 || buf[0] == '\0') return "unknown";
  return std::string(buf.data());
}

std::string cpuDescription() {
  std::ifstream in("/proc/cpuinfo");
  std::string model;
  unsigned logical = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("processor", 0) == 0) ++logical;
    if (model.empty() && line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        model = line.substr(colon + 1);
        model.erase(0, model.find_first_not_of(" \t"));
      }
    }
  }
  if (logical == 0) logical = std::thread::hardware_concurrency();
  if (model.empty()) model = "unknown CPU";
  return model + " (" + std::to_string(logical) + " logical CPUs)";
}

RunStamp RunStamp::now(std::string commit, const std::vector<std::string>& argv) {
  RunStamp s;
  s.commit = commit.empty() ? "unknown" : std::move(commit);
  s.host = hostName();
  s.cpu = cpuDescription();
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::array<char, 32> date{};
  std::strftime(date.data(), date.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  s.date_utc = date.data();
  for (std::size_t i = 0; i < argv.size(); ++i) {
    if (i > 0) s.command += ' ';
    s.command += shellQuote(argv[i]);
  }
  return s;
}

}  // namespace rope::sim
