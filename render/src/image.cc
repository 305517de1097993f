#include "rope/render/image.h"

#include "rope/render/errors.h"

#include <png.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rope::render {

Image::Image(int width_px, int height_px, int channels) {
  if (width_px <= 0) {
    throw InputError("", "width_px", std::to_string(width_px), "image width must be positive");
  }
  if (height_px <= 0) {
    throw InputError("", "height_px", std::to_string(height_px), "image height must be positive");
  }
  if (channels != 3 && channels != 4) {
    throw InputError("", "channels", std::to_string(channels), "must be 3 (RGB) or 4 (RGBA)");
  }
  width_px_ = width_px;
  height_px_ = height_px;
  channels_ = channels;
  pixels_.assign(static_cast<std::size_t>(width_px) * height_px * channels, 0);
}

void savePng(const Image& image, const std::string& path) {
  if (image.empty()) throw InputError(path, "image", "0x0", "cannot write an empty image");
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = image.channels() == 4 ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  // Encoded in memory, then written through a stream whose every step is checked:
  // png_image_write_to_file let a write into /dev/full pass as a success.
  const png_int_32 stride = image.width() * image.channels();
  png_alloc_size_t size = 0;
  if (png_image_write_get_memory_size(png, size, 0, image.data().data(), stride, nullptr) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InputError(path, "path", path, "cannot encode PNG: " + reason);
  }
  std::vector<unsigned char> bytes(size);
  if (png_image_write_to_memory(&png, bytes.data(), &size, 0, image.data().data(), stride,
                                nullptr) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InputError(path, "path", path, "cannot encode PNG: " + reason);
  }
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out)
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (out) out.flush();
  if (out) out.close();
  if (!out) {
    const int e = errno;
    throw InputError(
        path, "path", path,
        std::string("cannot write PNG: ") + (e != 0 ? std::strerror(e) : "write failed"));
  }
}

Image loadPng(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path, "path", path, "no such PNG file");
  }
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InputError(path, "path", path, "not a readable PNG: " + reason);
  }
  const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  png.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  if (png.width == 0 || png.height == 0) {
    png_image_free(&png);
    throw InputError(path, "path", path, "PNG has no pixels");
  }
  Image image(static_cast<int>(png.width), static_cast<int>(png.height), alpha ? 4 : 3);
  if (png_image_finish_read(&png, nullptr, image.data().data(), image.width() * image.channels(),
                            nullptr) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InputError(path, "path", path, "corrupt PNG: " + reason);
  }
  return image;
}

}  // namespace rope::render
