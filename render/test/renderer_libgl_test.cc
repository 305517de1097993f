// The renderer in a process that also links the system GL (glvnd's libOpenGL or libGL) before
// OSMesa, as VTK's rendering modules would: the gl* symbols then resolve to glvnd, where no
// context is current; the renderer must still draw, since it takes its entry points from
// OSMesaGetProcAddress.
#include "rope/render/renderer.h"

#include "test_scenes.h"

#include <GL/gl.h>
#include <gtest/gtest.h>

namespace rope::render {
namespace {

TEST(RendererWithLibGl, DrawsThroughOsMesaWhateverGlSymbolsResolveTo) {
  RenderOptions o;
  o.width_px = 160;
  o.height_px = 120;
  Renderer r(o);
  // This call goes to glvnd (linked first), where no context is current: no answer.
  EXPECT_EQ(glGetString(GL_RENDERER), nullptr);
  EXPECT_FALSE(r.glRenderer().empty());
  const Image im = r.render(test::roomScene(), CameraPreset::kOblique);
  EXPECT_LT(test::countNear(im, colors::kBackground, 0.01F), im.width() * im.height() * 3 / 4);
  EXPECT_GT(test::countNear(im, colors::kRopePath, 0.05F), 10);
}

}  // namespace
}  // namespace rope::render
