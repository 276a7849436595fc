// scene_import/texture.cpp — stb_image decoding, sRGB decode, mip chain and trilinear filtering.
#include "scene_import/texture.h"

#include <algorithm>
#include <cmath>

#include <stb/stb_image.h>

namespace tileshade::import {

double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

bool Texture::load(const ModelTexture& t, std::string* err) {
  levels_.clear();
  int w = t.width, h = t.height;
  std::vector<uint8_t> rgba;
  if (!t.pixels.empty()) {
    rgba = t.pixels;
  } else {
    int comp = 0;
    if (!stbi_info(t.path.c_str(), &w, &h, &comp)) {
      *err = t.path + ": cannot decode image: " + (stbi_failure_reason() ? stbi_failure_reason() : "unknown format");
      return false;
    }
    if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide) {
      *err = t.path + ": image size " + std::to_string(w) + "x" + std::to_string(h) + " outside 1..16384";
      return false;
    }
    unsigned char* data = stbi_load(t.path.c_str(), &w, &h, &comp, 4);
    if (!data) {
      *err = t.path + ": cannot decode image: " + (stbi_failure_reason() ? stbi_failure_reason() : "unknown");
      return false;
    }
    rgba.assign(data, data + size_t(w) * size_t(h) * 4);
    stbi_image_free(data);
  }
  if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide || rgba.size() != size_t(w) * size_t(h) * 4) {
    *err = (t.path.empty() ? std::string("embedded image") : t.path) + ": invalid image size";
    return false;
  }
  double lut[256];
  for (int i = 0; i < 256; ++i) lut[i] = t.srgb ? srgbToLinear(i / 255.0) : i / 255.0;
  Level base;
  base.w = w;
  base.h = h;
  base.texels.resize(size_t(w) * size_t(h));
  for (size_t i = 0; i < base.texels.size(); ++i)
    base.texels[i] = glm::vec4(float(lut[rgba[4 * i]]), float(lut[rgba[4 * i + 1]]), float(lut[rgba[4 * i + 2]]),
                               float(rgba[4 * i + 3] / 255.0));
  levels_.push_back(std::move(base));
  // Box-filtered mips down to 1x1 (odd sides clamp the second tap).
  while (levels_.back().w > 1 || levels_.back().h > 1) {
    const Level& p = levels_.back();
    Level n;
    n.w = std::max(1, p.w / 2);
    n.h = std::max(1, p.h / 2);
    n.texels.resize(size_t(n.w) * size_t(n.h));
    for (int y = 0; y < n.h; ++y)
      for (int x = 0; x < n.w; ++x) {
        const int x0 = std::min(2 * x, p.w - 1), x1 = std::min(2 * x + 1, p.w - 1);
        const int y0 = std::min(2 * y, p.h - 1), y1 = std::min(2 * y + 1, p.h - 1);
        const auto at = [&](int xx, int yy) { return p.texels[size_t(yy) * size_t(p.w) + size_t(xx)]; };
        n.texels[size_t(y) * size_t(n.w) + size_t(x)] = 0.25f * (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1));
      }
    levels_.push_back(std::move(n));
  }
  return true;
}

glm::dvec4 Texture::bilinear(const Level& l, glm::dvec2 uv) const {
  // Texel centres at (i + 0.5) / w; v = 0 is the image's first (top) row, the glTF convention (the OBJ
  // loader flips v to it).
  const double fx = uv.x * l.w - 0.5, fy = uv.y * l.h - 0.5;
  const double x0f = std::floor(fx), y0f = std::floor(fy);
  const double ax = fx - x0f, ay = fy - y0f;
  auto wrap = [](double i, int n) {
    const double m = std::fmod(i, double(n));
    return int(m < 0 ? m + n : m);
  };
  const int x0 = wrap(x0f, l.w), x1 = wrap(x0f + 1, l.w), y0 = wrap(y0f, l.h), y1 = wrap(y0f + 1, l.h);
  const auto at = [&](int x, int y) { return glm::dvec4(l.texels[size_t(y) * size_t(l.w) + size_t(x)]); };
  return glm::mix(glm::mix(at(x0, y0), at(x1, y0), ax), glm::mix(at(x0, y1), at(x1, y1), ax), ay);
}

glm::dvec4 Texture::sample(glm::dvec2 uv, double lod) const {
  if (levels_.empty()) return glm::dvec4(1.0);
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::dvec2(0.0);
  // Keep the coordinates small before scaling (repeat wrapping makes this exact up to rounding).
  uv -= glm::floor(uv);
  if (!std::isfinite(lod) || lod < 0) lod = 0;
  const double top = double(levels_.size() - 1);
  lod = std::min(lod, top);
  const int l0 = int(std::floor(lod));
  const int l1 = std::min(l0 + 1, int(top));
  const double f = lod - l0;
  const glm::dvec4 a = bilinear(levels_[size_t(l0)], uv);
  if (f <= 0.0 || l1 == l0) return a;
  return glm::mix(a, bilinear(levels_[size_t(l1)], uv), f);
}

}  // namespace tileshade::import
