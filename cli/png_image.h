// cli/png_image.h — 8-bit RGB/RGBA images written as PNG through libpng (the frame and the views).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tileshade::cli {

struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  ///< 4 * width * height, row 0 at the top
  void resize(int w, int h) { width = w; height = h; rgba.assign(size_t(w) * size_t(h) * 4, 0); }
  uint8_t* at(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
  const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

/// The PNG bytes of an RGBA image (libpng, default compression). False with *err on failure.
bool encodePngRgba(const Rgba8Image& image, std::vector<uint8_t>* out, std::string* err);
/// Writes it atomically (scene/atomic_file.h).
bool writePngRgba(const std::string& path, const Rgba8Image& image, std::string* err);
/// Base64 (RFC 4648, with padding) for data: URLs.
std::string base64(const std::vector<uint8_t>& bytes);

}  // namespace tileshade::cli
