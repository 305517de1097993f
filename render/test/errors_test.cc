#include "rope/render/errors.h"

#include <gtest/gtest.h>

namespace rope::render {
namespace {

TEST(RenderInputError, MessageNamesFileFieldAndValue) {
  const InputError e("a.png", "path", "a.png", "cannot write PNG");
  EXPECT_STREQ(e.what(), "a.png: path: cannot write PNG (got 'a.png')");
  EXPECT_EQ(e.file(), "a.png");
  EXPECT_EQ(e.field(), "path");
  EXPECT_EQ(e.value(), "a.png");
}

TEST(RenderInputError, EmptyPartsAreLeftOut) {
  EXPECT_STREQ(InputError("", "width_px", "0", "must be positive").what(),
               "width_px: must be positive (got '0')");
  EXPECT_STREQ(InputError("", "", "", "nothing").what(), "nothing");
}

}  // namespace
}  // namespace rope::render
