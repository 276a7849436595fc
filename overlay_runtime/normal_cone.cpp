// overlay_runtime/normal_cone.cpp — per-region normal cones and the back-facing light test (SHADING_REFERENCE 3.6).
#include <algorithm>
#include <cmath>

#include "overlay_runtime/cull_volume.h"

namespace tileshade {

namespace {
// Widening of the cone for float decoding of the normals in the kernel (the normals here are
// decoded from the same bytes, in double, so only rounding is left to cover).
constexpr double kConeMarginRad = 1e-3;
// Extra angle in the test, for the float evaluation of the test itself and of N . L in the kernel.
constexpr float kTestMarginRad = 2e-3f;
constexpr double kHalfPi = 1.5707963267948966;

glm::dvec3 decodeGB0Normal(uint32_t w) {
  const glm::dvec3 n(double(w & 0xFFu), double((w >> 8) & 0xFFu), double((w >> 16) & 0xFFu));
  const glm::dvec3 v = n * (2.0 / 255.0) - 1.0;  // b / 255 * 2 - 1 up to double rounding
  return v / std::sqrt(glm::dot(v, v));         // never zero: |component| >= 1/255
}
}  // namespace

NormalCone normalConeFromGB0(const uint32_t* gb0, const uint32_t* z, int stride, int width, int height) {
  NormalCone cone;
  glm::dvec3 sum(0.0);
  int count = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = size_t(y) * size_t(stride) + size_t(x);
      if (z[i] >= kSkyThreshold) continue;
      sum += decodeGB0Normal(gb0[i]);
      ++count;
    }
  const double len = glm::length(sum);
  if (count == 0 || !(len > 1e-6 * count)) return cone;
  const glm::dvec3 axis = sum / len;
  double cos_min = 1.0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = size_t(y) * size_t(stride) + size_t(x);
      if (z[i] < kSkyThreshold) cos_min = std::min(cos_min, glm::dot(axis, decodeGB0Normal(gb0[i])));
    }
  const double alpha = std::acos(std::clamp(cos_min, -1.0, 1.0)) + kConeMarginRad;
  if (!(alpha < kHalfPi)) return cone;
  cone.axis = glm::vec3(axis);
  cone.cos_alpha = float(std::cos(alpha));
  cone.usable = true;
  return cone;
}

// Every tile-to-light direction lies within beta = asin((rho + r_L + margin) / dist) of D, every
// normal within alpha of the axis; N . L <= 0 for all pairs iff angle(axis, D) >= 90 + alpha + beta.
// Angles are combined by the addition formulas (no trig calls); NaN anywhere returns false.
bool lightBehindNormalCone(const FrameLight& light, const NormalCone& cone, const RegionBounds& region) {
  if (!cone.usable) return false;
  const bool line = light.type == TS_LIGHT_LINE;
  const glm::vec3 lc = line ? (light.seg_a + light.seg_b) * 0.5f : light.seg_a;
  const float r_l = line ? 0.5f * glm::length(light.seg_b - light.seg_a) : 0.0f;
  const glm::vec3 d = lc - region.center;
  const float dist2 = glm::dot(d, d);
  const float s = region.radius + r_l + light.margin;
  if (!(dist2 > s * s)) return false;
  const float dist = std::sqrt(dist2);
  const float sin_b = std::min(1.0f, s / dist);
  const float cos_b = std::sqrt(std::max(0.0f, 1.0f - sin_b * sin_b));
  const float cos_a = std::clamp(cone.cos_alpha, -1.0f, 1.0f);
  const float sin_a = std::sqrt(std::max(0.0f, 1.0f - cos_a * cos_a));
  const float sin_ab = sin_a * cos_b + cos_a * sin_b, cos_ab = cos_a * cos_b - sin_a * sin_b;
  const float cm = std::cos(kTestMarginRad), sm = std::sin(kTestMarginRad);
  const float sin_t = sin_ab * cm + cos_ab * sm, cos_t = cos_ab * cm - sin_ab * sm;
  // cos_t > 0 with sin_t > 0: alpha + beta + margin < 90 degrees.
  if (!(cos_t > 0.0f && sin_t > 0.0f)) return false;
  return glm::dot(cone.axis, d) <= -sin_t * dist;
}

}  // namespace tileshade
