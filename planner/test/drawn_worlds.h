#pragma once
// What the drawn-world tests (drawn_straight_edge_test.cc, drawn_windows_test.cc) share: which
// worlds to draw, and the summary of one world's runs.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace rope::planner::drawn {

// Worlds 1..n, n = by_default unless ROPE_DRAWN_WORLDS says otherwise.
inline std::vector<int> drawnWorlds(int by_default) {
  const char* env = std::getenv("ROPE_DRAWN_WORLDS");
  const int n = env != nullptr ? std::max(1, std::atoi(env)) : by_default;
  std::vector<int> worlds(static_cast<std::size_t>(n));
  for (int w = 1; w <= n; ++w) worlds[static_cast<std::size_t>(w - 1)] = w;
  return worlds;
}

// World w's excesses over its optimum added to `all`, and its median and worst printed.
inline void keepWorld(int w, const std::string& what, double optimum_m, std::vector<double> world,
                      std::vector<double>& all) {
  if (world.empty()) return;
  all.insert(all.end(), world.begin(), world.end());
  std::sort(world.begin(), world.end());
  std::printf("world %2d (%s): optimum %.3f m; median %.3f%%, worst %.3f%% above it\n", w,
              what.c_str(), optimum_m, 100.0 * world[world.size() / 2], 100.0 * world.back());
}

}  // namespace rope::planner::drawn
