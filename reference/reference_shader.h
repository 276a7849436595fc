// reference/reference_shader.h — the double-precision scalar reference shader (the oracle).
#pragma once
#include <cstdint>

#include <glm/glm.hpp>

#include "scene/gbuffer.h"
#include "scene/hdr_image.h"
#include "scene/lights.h"

namespace tileshade {

enum class SpecularModel : uint8_t { Exact = 0, SphericalGaussian = 1 };

struct ReferenceOptions {
  SpecularModel specular = SpecularModel::Exact;
  int workers = 0;  ///< threads; 0 = all hardware threads
};

struct ReferenceStats {
  double seconds = 0;
  uint64_t lit_light_pixels = 0;        ///< (pixel, light) pairs with a non-zero contribution test passed
  uint64_t unknown_material_pixels = 0; ///< material id >= 6, shaded as standard
  uint64_t sky_pixels = 0;
};

/// Shades every pixel by docs/shading.md in double precision and stores it by the fp16 rule.
/// The camera must be valid (readGBufferExr checks it); returns false with *err otherwise.
bool renderReference(const GBuffer& gbuffer, const LightList& lights, const ReferenceOptions& options,
                     HdrImage* out, ReferenceStats* stats, std::string* err);

/// One pixel's linear RGB before the fp16 store, for tests. `lit` is false for sky pixels.
struct ReferencePixel {
  glm::dvec3 rgb{0.0};
  bool lit = false;
};
ReferencePixel shadeReferencePixel(const GBuffer& gbuffer, const LightList& lights, int x, int y,
                                   const ReferenceOptions& options);

}  // namespace tileshade
