#pragma once
// The sim tests' way of running a command (rope's binaries) and reading back what it wrote.

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace rope::sim::test {

// Runs `command` in the shell: its exit code, or -1 when it did not exit (a signal ended it).
inline int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The whole file at `path`, byte for byte; empty when it cannot be read.
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace rope::sim::test
