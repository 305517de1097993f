#include "rope/render/image.h"

#include "rope/render/errors.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace rope::render {
namespace {

using test::expectInputError;

Image pattern(int w, int h, int channels) {
  Image im(w, h, channels);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < channels; ++c) {
        im.at(x, y)[c] = static_cast<std::uint8_t>((x * 7 + y * 13 + c * 61) % 256);
      }
    }
  }
  return im;
}

TEST(RenderImage, ConstructsBlackImageOfTheGivenSize) {
  const Image im(5, 3, 4);
  EXPECT_EQ(im.width(), 5);
  EXPECT_EQ(im.height(), 3);
  EXPECT_EQ(im.channels(), 4);
  EXPECT_EQ(im.data().size(), 60U);
  for (auto v : im.data()) EXPECT_EQ(v, 0);
}

TEST(RenderImage, ZeroOrNegativeSizeNamesTheField) {
  EXPECT_EQ(expectInputError([] { Image(0, 10); }).field(), "width_px");
  EXPECT_EQ(expectInputError([] { Image(10, -2); }).field(), "height_px");
  const InputError e = expectInputError([] { Image(10, 10, 2); });
  EXPECT_EQ(e.field(), "channels");
  EXPECT_EQ(e.value(), "2");
}

TEST(RenderPng, RoundTripRgbAndRgba) {
  for (int channels : {3, 4}) {
    const Image im = pattern(37, 21, channels);
    const std::string path = "roundtrip" + std::to_string(channels) + ".png";
    savePng(im, path);
    const Image back = loadPng(path);
    EXPECT_EQ(back, im) << channels << " channels";
  }
}

TEST(RenderPng, SameImageGivesSameBytes) {
  const Image im = pattern(64, 48, 3);
  savePng(im, "bytes_a.png");
  savePng(im, "bytes_b.png");
  std::ifstream a("bytes_a.png", std::ios::binary);
  std::ifstream b("bytes_b.png", std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string sb((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb);
}

TEST(RenderPng, UnwritablePathThrowsNamingIt) {
  const std::string path = "no_such_dir/sub/out.png";
  const InputError e = expectInputError([&] { savePng(pattern(4, 4, 3), path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
}

TEST(RenderPng, EmptyImageIsNotWritten) {
  const InputError e = expectInputError([] { savePng(Image(), "empty.png"); });
  EXPECT_EQ(e.file(), "empty.png");
  EXPECT_FALSE(std::filesystem::exists("empty.png"));
}

TEST(RenderPng, MissingFileThrowsNamingIt) {
  const InputError e = expectInputError([] { (void)loadPng("missing.png"); });
  EXPECT_EQ(e.file(), "missing.png");
  EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos);
}

TEST(RenderPng, NotAPngThrowsNamingIt) {
  {
    std::ofstream f("garbage.png");
    f << "this is not a PNG file";
  }
  EXPECT_EQ(expectInputError([] { (void)loadPng("garbage.png"); }).file(), "garbage.png");
  EXPECT_EQ(expectInputError([] { (void)loadPng("."); }).file(), ".");
}

TEST(RenderPng, TruncatedPngThrows) {
  savePng(pattern(50, 50, 3), "full.png");
  std::ifstream in("full.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  {
    std::ofstream out("truncated.png", std::ios::binary);
    out << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_EQ(expectInputError([] { (void)loadPng("truncated.png"); }).file(), "truncated.png");
}

// A full disk is an error, and the device stays: libpng's png_image_write_to_file reported this
// as a success or, failing, removed the output by name (as root, /dev/full itself).
TEST(RenderPng, DevFullThrowsAndStays) {
  const std::filesystem::path link = std::filesystem::path(::testing::TempDir()) / "full.png";
  std::filesystem::remove(link);
  std::filesystem::create_symlink("/dev/full", link);
  EXPECT_THROW(savePng(Image(64, 48, 3), link.string()), InputError);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/full"));
}

}  // namespace
}  // namespace rope::render
