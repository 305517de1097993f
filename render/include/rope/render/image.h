#pragma once
/// @file
/// An 8-bit RGB or RGBA image buffer and its PNG reader and writer (libpng).

#include <cstdint>
#include <string>
#include <vector>

namespace rope::render {

/// An 8-bit image, rows top to bottom, channels interleaved (RGB or RGBA). Copyable value.
class Image {
 public:
  /// An empty 0x0 image.
  Image() = default;
  /// A black (all zero) image.
  /// @throws InputError naming "width_px", "height_px" or "channels" when a size is not positive
  ///         or channels is not 3 or 4.
  Image(int width_px, int height_px, int channels = 3);

  [[nodiscard]] int width() const { return width_px_; }
  [[nodiscard]] int height() const { return height_px_; }
  [[nodiscard]] int channels() const { return channels_; }
  [[nodiscard]] bool empty() const { return pixels_.empty(); }

  /// The first channel of pixel (x, y), (0, 0) being the top-left corner. No bounds check.
  [[nodiscard]] std::uint8_t* at(int x, int y) {
    return pixels_.data() + (static_cast<std::size_t>(y) * width_px_ + x) * channels_;
  }
  [[nodiscard]] const std::uint8_t* at(int x, int y) const {
    return pixels_.data() + (static_cast<std::size_t>(y) * width_px_ + x) * channels_;
  }
  [[nodiscard]] std::vector<std::uint8_t>& data() { return pixels_; }
  [[nodiscard]] const std::vector<std::uint8_t>& data() const { return pixels_; }

  friend bool operator==(const Image&, const Image&) = default;

 private:
  int width_px_ = 0;
  int height_px_ = 0;
  int channels_ = 3;
  std::vector<std::uint8_t> pixels_;
};

/// Writes `image` as an 8-bit RGB or RGBA PNG. Output bytes are a pure function of the image.
/// @throws InputError naming the path when the image is empty or the file cannot be written.
void savePng(const Image& image, const std::string& path);

/// Reads a PNG of any colour type as 8-bit RGB (or RGBA when the file has alpha).
/// @throws InputError naming the path when the file is missing or not a readable PNG.
[[nodiscard]] Image loadPng(const std::string& path);

}  // namespace rope::render
