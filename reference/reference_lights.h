// reference/reference_lights.h — light setup (docs/shading.md §3), one light at one pixel (§4), culling bounds.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "reference/reference_shader.h"
#include "scene/gbuffer.h"
#include "scene/lights.h"

namespace tileshade::ref {

/// A light after the per-frame setup of §3, in camera-relative space, plus a conservative bound.
struct PreparedLight {
  LightType type = LightType::Point;
  glm::dvec3 radiance{0.0};  ///< C = color * intensity, clamped per channel
  double threshold = 0;      ///< -1 / (TS_ATT_BIAS + R^2)
  glm::dvec3 position{0.0};  ///< point/spot position, line start A
  glm::dvec3 ab{0.0};        ///< line: B - A
  double ab2 = 0;            ///< line: AB.AB
  glm::dvec3 axis{0.0, 0.0, -1.0};  ///< spot: unit axis D
  double spot_scale = 0, spot_offset = 0;
  bool diffuse_only = false;
  uint8_t stencil_mask = 0;
  int num_clip_planes = 0;
  glm::dvec4 clip_planes[kMaxClipPlanes];  ///< offset by the camera position
  // Conservative support bound (with a safety margin): att > 0 only inside both.
  glm::dvec3 bound_center{0.0};
  double bound_radius = 0;
  glm::dvec3 box_min{0.0}, box_max{0.0};
};

/// §3: camera-relative, clamped, spot constants, clip planes moved; R = 0 (and non-finite) dropped.
std::vector<PreparedLight> prepareLights(const LightList& lights, const glm::dvec3& camera_position);

/// A decoded G-buffer pixel (§1, §2), camera-relative.
struct Surface {
  glm::dvec3 P{0.0}, V{0.0, 0.0, 1.0}, N{0.0, 0.0, 1.0};
  glm::dvec3 albedo{0.0};
  glm::dvec3 f0{0.0};        ///< Fresnel base: albedo for metallic, grey f0 otherwise
  glm::dvec3 base{0.0};      ///< ambient + emission
  double power = 2;          ///< specular power n
  double m = 0;              ///< material parameter
  uint8_t material = 0;      ///< id as stored (unknown ids shade as standard)
  uint8_t stencil = 0;
  bool specular = false;     ///< specular presence
};

/// §1, §2: decodes G-buffer pixel i at camera-relative position P (v_fallback: viewFallback()).
Surface decodeSurface(const GBuffer& g, size_t i, const glm::dvec3& P, const glm::dvec3& v_fallback);

/// The view-vector fallback: the camera's backward axis (+z of camera space) in world space.
glm::dvec3 viewFallback(const Camera& camera);

/// Adds one light's contribution to *rgb. Returns true when every mask passed and att > 0 (the
/// "lit light-pixel" of the statistics); false means the contribution is exactly zero.
bool addLight(const PreparedLight& light, const Surface& s, SpecularModel model, glm::dvec3* rgb);

/// Conservative: false only when no point of the box [lo, hi] can receive the light.
bool lightMayTouchBox(const PreparedLight& light, const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace tileshade::ref
