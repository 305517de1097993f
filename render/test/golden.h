#pragma once
// Golden-image comparison for the render tests (test-only header).
//
// compareToGolden(actual, "name") compares `actual` with render/test/golden/name.png (or with
// name.png in the golden_dir given as the last argument: the scenario tests keep theirs in
// tests/golden). On a
// mismatch it writes <build>/test_output/render_golden/name.actual.png and name.diff.png and
// returns a failure naming them. With ROPE_UPDATE_GOLDEN=1 in the environment it rewrites the
// golden instead (then review and commit the new PNG).

#include "rope/render/errors.h"
#include "rope/render/image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

namespace rope::render::test {

struct GoldenTolerance {
  double max_mean_abs_diff = 1.5;         // mean |actual - golden| per channel, in levels (0-255)
  int level_threshold = 24;               // a pixel "differs" when a channel is off by more
  double max_differing_fraction = 0.005;  // fraction of such pixels allowed
};

inline std::string defaultGoldenDir() {
  return std::string(ROPE_SOURCE_DIR) + "/render/test/golden";
}

inline ::testing::AssertionResult compareToGolden(
    const Image& actual, const std::string& name, const GoldenTolerance& tol = {},
    const std::string& golden_dir = defaultGoldenDir()) {
  const std::string golden_path = golden_dir + "/" + name + ".png";
  const char* update = std::getenv("ROPE_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    savePng(actual, golden_path);
    std::cout << "updated golden " << golden_path << "\n";
    return ::testing::AssertionSuccess();
  }
  const std::filesystem::path out_dir =
      std::filesystem::path(ROPE_BINARY_DIR) / "test_output" / "render_golden";
  std::filesystem::create_directories(out_dir);
  const std::string actual_path = (out_dir / (name + ".actual.png")).string();
  const std::string diff_path = (out_dir / (name + ".diff.png")).string();
  Image golden;
  try {
    golden = loadPng(golden_path);
  } catch (const InputError& e) {
    savePng(actual, actual_path);
    return ::testing::AssertionFailure() << e.what() << "; actual image saved to " << actual_path
                                         << " (run with ROPE_UPDATE_GOLDEN=1 to create it)";
  }
  if (golden.width() != actual.width() || golden.height() != actual.height() ||
      golden.channels() != actual.channels()) {
    savePng(actual, actual_path);
    return ::testing::AssertionFailure()
           << "size mismatch: golden " << golden.width() << "x" << golden.height() << "x"
           << golden.channels() << ", actual " << actual.width() << "x" << actual.height() << "x"
           << actual.channels() << "; actual saved to " << actual_path;
  }
  Image diff(actual.width(), actual.height(), 3);
  double sum = 0.0;
  long differing = 0;
  const int c = actual.channels();
  for (int y = 0; y < actual.height(); ++y) {
    for (int x = 0; x < actual.width(); ++x) {
      int worst = 0;
      for (int k = 0; k < c; ++k) {
        const int d = std::abs(int{actual.at(x, y)[k]} - int{golden.at(x, y)[k]});
        sum += d;
        worst = std::max(worst, d);
      }
      differing += worst > tol.level_threshold ? 1 : 0;
      const auto v = static_cast<std::uint8_t>(std::min(255, worst * 4));
      diff.at(x, y)[0] = v;
      diff.at(x, y)[1] = v;
      diff.at(x, y)[2] = v;
    }
  }
  const double pixels = static_cast<double>(actual.width()) * actual.height();
  const double mean = sum / (pixels * c);
  const double fraction = static_cast<double>(differing) / pixels;
  if (mean <= tol.max_mean_abs_diff && fraction <= tol.max_differing_fraction) {
    return ::testing::AssertionSuccess();
  }
  savePng(actual, actual_path);
  savePng(diff, diff_path);
  return ::testing::AssertionFailure()
         << name << " differs from " << golden_path << ": mean abs diff " << mean << " (max "
         << tol.max_mean_abs_diff << "), " << 100.0 * fraction << "% pixels off by more than "
         << tol.level_threshold << " levels (max " << 100.0 * tol.max_differing_fraction
         << "%). Actual: " << actual_path << " Diff (x4): " << diff_path;
}

}  // namespace rope::render::test
