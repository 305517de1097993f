#pragma once
// The best-known costs of worlds/best_known/<world>.json, the reference of the benchmarks'
// "above best %" columns.

#include "rope/sim/core/errors.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

namespace rope::sim::bench {

/// The stored best-known cost of `file`, when it was measured on the map with this FNV-1a 64
/// hash: a cost on another map (another lidar run, mapper or checker) is not comparable, and is
/// left out with a line on stdout saying so. No hash (a flight, which maps the world itself):
/// the cost whatever map it was measured on. Nothing when the file cannot be opened.
/// @throws rope::sim::InputError naming the file when it is not JSON, has no cost_m, or its
///         cost is not positive.
inline std::optional<double> readBestKnown(const std::filesystem::path& file,
                                           const std::optional<std::string>& map_hash) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    const double c = j.at("cost_m").get<double>();
    if (!std::isfinite(c) || c <= 0.0) {
      throw InputError(file.string(), "cost_m", std::to_string(c), "must be positive");
    }
    const std::string stored = j.value("map_fnv1a64", std::string());
    if (map_hash && stored != *map_hash) {
      std::cout << file.string() << ": measured on another map (map_fnv1a64 '" << stored
                << "', this map " << *map_hash << "): not used; this run's best is the reference\n";
      return std::nullopt;
    }
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "cost_m", "",
                     std::string("unreadable best-known file: ") + e.what());
  }
}

}  // namespace rope::sim::bench
