// Golden images of the analytic room scene, one per camera preset. Regenerate with
//   ROPE_UPDATE_GOLDEN=1 ctest --test-dir <build> -R render_golden
// then look at render/test/golden/*.png and commit them.
#include "rope/render/renderer.h"

#include "golden.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <ostream>

namespace rope::render {

// Names the preset in gtest's messages.
inline void PrintTo(CameraPreset p, std::ostream* os) { *os << toString(p); }

namespace {

class RendererGolden : public ::testing::TestWithParam<CameraPreset> {};

TEST_P(RendererGolden, MatchesCommittedImage) {
  RenderOptions o;
  o.width_px = 400;
  o.height_px = 300;
  o.supersample = 2;
  Renderer r(o);
  Scene s = test::roomScene();
  const Image im = r.render(s, GetParam());
  EXPECT_TRUE(test::compareToGolden(im, "room_" + toString(GetParam())));
}

INSTANTIATE_TEST_SUITE_P(Presets, RendererGolden,
                         ::testing::Values(CameraPreset::kSide, CameraPreset::kTop,
                                           CameraPreset::kOblique),
                         [](const auto& info) { return toString(info.param); });

TEST(RendererGoldenCompare, DetectsAChangedImage) {
  // The comparison itself must fire: a room render with one layer moved is not the golden.
  if (std::getenv("ROPE_UPDATE_GOLDEN") != nullptr) GTEST_SKIP() << "updating goldens";
  RenderOptions o;
  o.width_px = 400;
  o.height_px = 300;
  Renderer r(o);
  Scene s = test::roomScene();
  for (auto& p : s.polylines[1].points) p.z() += 1.5;
  s.markers[1].radius_m *= 2.0;
  EXPECT_FALSE(test::compareToGolden(r.render(s, CameraPreset::kSide), "room_side"));
}

}  // namespace
}  // namespace rope::render
