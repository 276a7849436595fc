// overlay_runtime/normal_cone.cpp — per-region normal cones and the back-facing light test (SHADING_REFERENCE 3.6).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "overlay_runtime/cull_volume.h"

namespace tileshade {

namespace {
// Widening of the cone for float decoding of the normals in the kernel (the normals here are
// decoded from the same bytes, in double, so only rounding is left to cover).
constexpr double kConeMarginRad = 1e-3;
// Extra angle in the test, for the float evaluation of the test itself and of N . L in the kernel.
constexpr float kTestMarginRad = 2e-3f;
constexpr double kHalfPi = 1.5707963267948966;

}  // namespace

// Decodes and normalises every pixel's normal once, branch-free so the loops vectorise (sky
// pixels get weight 0), then takes the axis and the widest angle from it. Float decoding
// (b * 2/255 - 1, error ~1e-7) is far inside kConeMarginRad.
NormalCone normalConeFromGB0(const uint32_t* gb0, const uint32_t* z, int stride, int width, int height) {
  NormalCone cone;
  if (width <= 0 || height <= 0 || width * height > int(TS_SUBTILE_PIXELS)) return cone;
  alignas(64) float nx[TS_SUBTILE_PIXELS], ny[TS_SUBTILE_PIXELS], nz[TS_SUBTILE_PIXELS],
      live[TS_SUBTILE_PIXELS];
  const int n = width * height;
  for (int y = 0; y < height; ++y) {
    const uint32_t* g = gb0 + size_t(y) * size_t(stride);
    const uint32_t* zz = z + size_t(y) * size_t(stride);
    float* ox = nx + y * width;
    float* oy = ny + y * width;
    float* oz = nz + y * width;
    float* ol = live + y * width;
    for (int x = 0; x < width; ++x) {
      const uint32_t w = g[x];
      const float a = float(w & 0xFFu) * (2.0f / 255.0f) - 1.0f;
      const float b = float((w >> 8) & 0xFFu) * (2.0f / 255.0f) - 1.0f;
      const float c = float((w >> 16) & 0xFFu) * (2.0f / 255.0f) - 1.0f;
      const float inv = 1.0f / std::sqrt(a * a + b * b + c * c);  // never zero: |component| >= 1/255
      ox[x] = a * inv;
      oy[x] = b * inv;
      oz[x] = c * inv;
      ol[x] = zz[x] < kSkyThreshold ? 1.0f : 0.0f;
    }
  }
  // The sums and the minimum in 8 lanes: a float sum in one chain does not vectorise (its order is
  // fixed), and any axis is a valid cone axis, since cos_min is measured from the axis used. The
  // minimum is exact in any order. Pixels past n (up to the next multiple of 8) have weight 0.
  typedef float v8 __attribute__((vector_size(32)));
  const int n8 = (n + 7) & ~7;
  for (int k = n; k < n8; ++k) nx[k] = ny[k] = nz[k] = live[k] = 0.0f;
  auto load8 = [](const float* p) {
    v8 v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  };
  v8 vx = {}, vy = {}, vz = {}, vc = {};
  for (int k = 0; k < n8; k += 8) {
    const v8 a = load8(nx + k), b = load8(ny + k), c = load8(nz + k), l = load8(live + k);
    vx += a * l;
    vy += b * l;
    vz += c * l;
    vc += l;
  }
  float sx = 0.0f, sy = 0.0f, sz = 0.0f, count = 0.0f;
  for (int i = 0; i < 8; ++i) {
    sx += vx[i];
    sy += vy[i];
    sz += vz[i];
    count += vc[i];
  }
  const double len = std::sqrt(double(sx) * sx + double(sy) * sy + double(sz) * sz);
  if (count == 0.0f || !(len > 1e-6 * count)) return cone;
  const float ax = float(sx / len), ay = float(sy / len), az = float(sz / len);
  const v8 bx = {ax, ax, ax, ax, ax, ax, ax, ax}, by = {ay, ay, ay, ay, ay, ay, ay, ay},
           bz = {az, az, az, az, az, az, az, az}, one = {1, 1, 1, 1, 1, 1, 1, 1};
  v8 vmin = one;
  for (int k = 0; k < n8; k += 8) {
    const v8 a = load8(nx + k), b = load8(ny + k), c = load8(nz + k), l = load8(live + k);
    const v8 d = bx * a + by * b + bz * c;
    vmin = __builtin_elementwise_min(vmin, l != 0.0f ? d : one);
  }
  float cos_min = 1.0f;
  for (int i = 0; i < 8; ++i) cos_min = std::min(cos_min, vmin[i]);
  const double alpha = std::acos(std::clamp(double(cos_min), -1.0, 1.0)) + kConeMarginRad;
  if (!(alpha < kHalfPi)) return cone;
  cone.axis = glm::vec3(ax, ay, az);
  cone.cos_alpha = float(std::cos(alpha));
  cone.usable = true;
  return cone;
}

// Every normal v of the box has v . axis >= dot_min (linear in v: least at a corner) and
// |v| <= len_max (convex: greatest at a corner), so with dot_min > 0 its angle to the axis is at
// most acos(dot_min / len_max). Decoded in double as the kernel decodes in float (b * 2/255 - 1;
// the float rounding, ~1e-7, is inside kConeMarginRad, as for normalConeFromGB0).
NormalCone normalConeFromByteBox(uint32_t lo, uint32_t hi) {
  NormalCone cone;
  double box[2][3];
  for (int c = 0; c < 3; ++c) {
    const uint32_t l = (lo >> (8 * c)) & 0xFFu, h = (hi >> (8 * c)) & 0xFFu;
    if (l > h) return cone;  // no live pixel
    box[0][c] = double(l) * (2.0 / 255.0) - 1.0;
    box[1][c] = double(h) * (2.0 / 255.0) - 1.0;
  }
  const glm::dvec3 mid = (glm::dvec3(box[0][0], box[0][1], box[0][2]) + glm::dvec3(box[1][0], box[1][1], box[1][2])) * 0.5;
  const double mid_len = glm::length(mid);
  if (!(mid_len > 1e-6)) return cone;
  const glm::dvec3 axis = mid / mid_len;
  double dot_min = std::numeric_limits<double>::infinity(), len_max = 0.0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 v(box[k & 1][0], box[(k >> 1) & 1][1], box[(k >> 2) & 1][2]);
    dot_min = std::min(dot_min, glm::dot(axis, v));
    len_max = std::max(len_max, glm::length(v));
  }
  if (!(dot_min > 0.0) || !(len_max > 0.0)) return cone;
  const double alpha = std::acos(std::clamp(dot_min / len_max, -1.0, 1.0)) + kConeMarginRad;
  if (!(alpha < kHalfPi)) return cone;
  cone.axis = glm::vec3(axis);
  cone.cos_alpha = float(std::cos(alpha));
  cone.usable = true;
  return cone;
}

NormalConeTest NormalConeTest::forMaxNL(double max_nl) {
  NormalConeTest t;
  if (max_nl == 0.0) {  // shipping: exactly the constants the test always used
    t.cos_margin = std::cos(kTestMarginRad);
    t.sin_margin = std::sin(kTestMarginRad);
    return t;
  }
  // N . L <= c for every pair iff angle(axis, D) >= 90 + alpha + beta - asin(c): the margin
  // becomes kTestMarginRad - asin(c), which may be negative (the sum may then be below 0).
  const float m = kTestMarginRad - float(std::asin(std::clamp(max_nl, 0.0, 0.999)));
  t.cos_margin = std::cos(m);
  t.sin_margin = std::sin(m);
  t.min_sin = -1.0f;
  return t;
}

// Every tile-to-light direction lies within beta = asin((rho + r_L + margin) / dist) of D, every
// normal within alpha of the axis; N . L <= 0 for all pairs iff angle(axis, D) >= 90 + alpha + beta.
// Angles are combined by the addition formulas (no trig calls); NaN anywhere returns false.
bool lightBehindNormalCone(const FrameLight& light, const NormalCone& cone, const RegionBounds& region,
                           const NormalConeTest& test) {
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
  const float cm = test.cos_margin, sm = test.sin_margin;
  const float sin_t = sin_ab * cm + cos_ab * sm, cos_t = cos_ab * cm - sin_ab * sm;
  // Shipping: cos_t > 0 with sin_t > 0, alpha + beta + margin < 90 degrees; a threshold lets the
  // total be negative (then a light somewhat in front of the cone's plane is culled too).
  if (!(cos_t > 0.0f && sin_t > test.min_sin)) return false;
  return glm::dot(cone.axis, d) <= -sin_t * dist;
}

}  // namespace tileshade
