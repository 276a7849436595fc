// cli/flip_png.cpp — a FLIP error map as an RGBA8 image (opaque), for PNG output and HTML pages.
#include "cli/flip_png.h"

namespace tileshade::cli {

Rgba8Image flipMapImage(const FlipMap& map) {
  Rgba8Image img;
  img.resize(map.width, map.height);
  const std::vector<unsigned char> rgb = flipMapToRgb8(map);
  for (size_t i = 0; i < map.error.size(); ++i) {
    img.rgba[4 * i] = rgb[3 * i];
    img.rgba[4 * i + 1] = rgb[3 * i + 1];
    img.rgba[4 * i + 2] = rgb[3 * i + 2];
    img.rgba[4 * i + 3] = 255;
  }
  return img;
}

}  // namespace tileshade::cli
