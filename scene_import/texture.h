// scene_import/texture.h — decoded textures: sRGB to linear, a box-filtered mip chain, trilinear lookup.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene_import/model.h"

namespace tileshade::import {

/// Largest texture side accepted; larger images are a warning and the fallback colour.
constexpr int kMaxTextureSide = 16384;

class Texture {
 public:
  /// Decodes a model texture (file through stb_image, or the loader's RGBA bytes). sRGB textures
  /// are converted to linear before the mips are built, so filtering averages light, not codes.
  bool load(const ModelTexture& t, std::string* err);
  bool valid() const { return !levels_.empty(); }
  int width() const { return valid() ? levels_[0].w : 0; }
  int height() const { return valid() ? levels_[0].h : 0; }
  int levels() const { return int(levels_.size()); }
  /// Trilinear lookup with repeat wrapping; lod 0 is the full image, fractional lods blend levels.
  glm::dvec4 sample(glm::dvec2 uv, double lod) const;

 private:
  struct Level {
    int w = 0, h = 0;
    std::vector<glm::vec4> texels;
  };
  glm::dvec4 bilinear(const Level& l, glm::dvec2 uv) const;
  std::vector<Level> levels_;
};

/// sRGB code value (0..1) to linear.
double srgbToLinear(double c);

}  // namespace tileshade::import
