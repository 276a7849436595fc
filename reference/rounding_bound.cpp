// reference/rounding_bound.cpp — the per-pixel light-vector rounding bound of the float kernel and the check of an image against it.
#include "reference/rounding_bound.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference/reference_lights.h"
#include "scene/camera.h"
#include "scene/image_compare.h"

namespace tileshade {

namespace {

constexpr int kTile = 64;        // TS_TILE_SIZE (kernel_abi.h)
constexpr double kUnit = 0x1p-24;  // float's unit roundoff

}  // namespace

bool kernelTileOrigin(const GBuffer& g, const CameraRelative& cam, int x, int y, glm::dvec3* origin) {
  const int x0 = x / kTile * kTile, y0 = y / kTile * kTile;
  uint32_t zmin = 0xFFFFFFFFu;
  for (int yy = y0; yy < std::min(y0 + kTile, g.height); ++yy)
    for (int xx = x0; xx < std::min(x0 + kTile, g.width); ++xx) {
      const uint32_t z = g.z[g.index(xx, yy)];
      if (z < kSkyThreshold) zmin = std::min(zmin, z >> 8);
    }
  if (zmin == 0xFFFFFFFFu) return false;
  const glm::dvec4 ndc((x0 + 0.5 * kTile) * 2.0 / g.width - 1.0, 1.0 - (y0 + 0.5 * kTile) * 2.0 / g.height,
                       double(zmin) / kDepth24Scale, 1.0);
  const glm::dvec4 h = cam.ndc_to_relative * ndc;
  *origin = glm::dvec3(h) / h.w;
  return true;
}

glm::dvec3 lightVectorRoundingBound(const GBuffer& g, const LightList& lights, int x, int y,
                                    const ReferenceOptions& options, double gamma) {
  CameraRelative cam;
  std::string err;
  const size_t i = g.index(x, y);
  if (!makeCameraRelative(g.camera, &cam, &err) || g.z[i] >= kSkyThreshold) return glm::dvec3(0.0);
  glm::dvec3 origin;
  if (!kernelTileOrigin(g, cam, x, y, &origin)) return glm::dvec3(0.0);
  const glm::dvec3 P = reconstructPosition(cam, x, y, g.width, g.height, g.z[i] >> 8);
  const ref::Surface s = ref::decodeSurface(g, i, P, ref::viewFallback(g.camera));
  const std::vector<ref::PreparedLight> prepared = ref::prepareLights(lights, cam.position);
  glm::dvec3 bound(0.0);
  for (const ref::PreparedLight& l : prepared) {
    glm::dvec3 base(0.0);
    ref::addLight(l, s, options.specular, &base);
    const double delta = gamma * kUnit *
                         std::max(glm::length(P - origin), glm::length(l.position - origin) + glm::length(l.ab));
    glm::dvec3 largest(0.0);
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {-1.0, 1.0}) {
        ref::PreparedLight moved = l;
        moved.position[axis] += sign * delta;
        glm::dvec3 rgb(0.0);
        ref::addLight(moved, s, options.specular, &rgb);
        largest = glm::max(largest, glm::abs(rgb - base));
      }
    bound += largest;
  }
  return std::sqrt(3.0) * bound;
}

bool checkRoundingBound(const GBuffer& g, const LightList& lights, const HdrImage& reference, const HdrImage& test,
                        double target, const ReferenceOptions& options, RoundingBoundCheck* out, std::string* err) {
  if (reference.width != g.width || reference.height != g.height || test.width != g.width ||
      test.height != g.height) {
    *err = "rounding bound: image and G-buffer sizes differ";
    return false;
  }
  *out = RoundingBoundCheck{};
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.index(x, y);
      double r[3], t[3];
      for (int c = 0; c < 3; ++c) {
        r[c] = halfToFloat(reference.rgba[4 * i + size_t(c)]);
        t[c] = halfToFloat(test.rgba[4 * i + size_t(c)]);
      }
      if (std::max({r[0], r[1], r[2]}) < kCompareFloor) continue;
      ++out->pixels;
      bool conditioned = false;
      for (int c = 0; c < 3; ++c)
        conditioned |= !(std::fabs(t[c] - r[c]) <= target * std::max(std::fabs(r[c]), kCompareFloor));
      if (!conditioned) continue;
      ++out->conditioned;
      const glm::dvec3 b = lightVectorRoundingBound(g, lights, x, y, options);
      double ratio = 0;
      for (int c = 0; c < 3; ++c) {
        const double allowed = target * std::max(std::fabs(r[c]), kCompareFloor) + b[c];
        ratio = std::max(ratio, std::isfinite(t[c]) ? std::fabs(t[c] - r[c]) / allowed : INFINITY);
      }
      if (!(ratio <= 1.0)) ++out->beyond_bound;
      if (!(ratio <= out->worst_ratio)) {
        out->worst_ratio = ratio;
        out->worst_x = x;
        out->worst_y = y;
      }
    }
  return true;
}

}  // namespace tileshade
