// overlay_runtime/cull_volume.h — bounds of a screen region (tile, subtile, whole frame) between
// depth extents, and conservative tests of a light against them.
#pragma once
#include <cstdint>

#include <glm/glm.hpp>

#include "overlay_runtime/frame_setup.h"
#include "scene/camera.h"

namespace tileshade {

/// The frustum slice of a pixel rectangle between two depths, in camera-relative space.
struct RegionBounds {
  glm::vec4 planes[6];         ///< inward: dot(plane.xyz, p) + plane.w >= 0 inside (4 sides, near, far)
  glm::vec3 corners[8];        ///< rectangle corners at zmin (0-3) and zmax (4-7); index bit 0: x1
                               ///< (else x0), bit 1: y1 (else y0), bit 2: zmax (else zmin)
  glm::vec3 aabb_min, aabb_max;
  glm::vec3 center;            ///< bounding sphere of the corners
  float radius = 0.0f;
  /// Whether the AABB, centre and radius are all finite: set by regionBounds(); -1 = unknown
  /// (checked on every test).
  int8_t inputs_finite = -1;
  /// max over the corners of |x| + |y| + |z| (the float-error scale of the separating-axis
  /// tests): set by regionBounds(); negative = computed on every test.
  float corner_l1_max = -1.0f;
};

/// Bounds of pixels [x0, x1) x [y0, y1) (pixel edges, so every pixel centre is inside) whose
/// depth24 lies in [zmin, zmax].
RegionBounds regionBounds(const CameraRelative& camera, int width, int height, int x0, int y0,
                          int x1, int y1, uint32_t zmin, uint32_t zmax);

/// False only when the light provably contributes exactly zero to every point of the region:
/// plane test AND exact sphere-AABB (Arvo) test for the bounding sphere, capsule test for lines,
/// cone test for spots (SHADING_REFERENCE 3.4, 3.5), plus further separating axes against the
/// region's corners (each one conservative on its own). NaN or Inf in any input keeps the light.
bool lightTouchesRegion(const FrameLight& light, const RegionBounds& region);

/// The rest of lightTouchesRegion for a spot light whose culling inputs and region are finite and
/// whose bounding sphere the region does not exclude: false when its cone does (LightBoundsBatch
/// calls it after the sphere test in its lanes).
bool spotConeTouchesRegion(const FrameLight& light, const RegionBounds& region);

/// Every float of the light's culling volumes (segment, sphere, reach, margin) is finite.
bool lightCullInputsFinite(const FrameLight& light);

/// How a light's clip planes relate to a region.
enum class PlaneCoverage : uint8_t {
  None,        ///< the light has no clip planes
  AllInside,   ///< every point of the region passes every plane: per-pixel tests can be skipped
  AllOutside,  ///< some plane rejects every point: the light contributes nothing
  Partial,     ///< per-pixel tests needed
};
PlaneCoverage clipPlaneCoverage(const FrameLight& light, const RegionBounds& region);

/// A conservative cone containing every unit normal of a region's non-sky pixels.
struct NormalCone {
  glm::vec3 axis{0.0f, 0.0f, 1.0f};
  float cos_alpha = -1.0f;  ///< cosine of the half-angle (already widened by a margin)
  bool usable = false;      ///< false: never cull by it (spread >= 90 degrees, or no pixels)
};

/// Accumulates decoded normals (GB0 bytes, as the kernel decodes them) into a cone.
NormalCone normalConeFromGB0(const uint32_t* gb0, const uint32_t* z, int stride, int width, int height);
/// A cone containing every normal whose GB0 bytes lie in the box lo..hi (bytes 0-2 of each: per
/// component, the least and the greatest byte of the region's live pixels), from the box's corners
/// alone: no pass over the pixels, wider than normalConeFromGB0's where the normals curve.
NormalCone normalConeFromByteBox(uint32_t lo, uint32_t hi);

/// How conservative the back-facing test is: the extra angle added to cone + light spread
/// (cos, sin), and the least sine of the total it accepts. The shipping test (max N.L 0) culls a
/// light only when N . L <= 0 for every pair, with a 2e-3 rad margin for float; a threshold
/// c > 0 (an approximation, `RenderOptions::normal_cone_max_nl`) also culls lights whose N . L is
/// at most about c for every normal of the cone and every direction from the region.
struct NormalConeTest {
  bool enabled = true;  ///< RenderOptions::normal_cone_cull: false skips the stage (and the cone)
  bool byte_box = true;  ///< RenderOptions::byte_box_cone: the cone from the scan's byte box
  float cos_margin = 1.0f, sin_margin = 0.0f;
  float min_sin = 0.0f;  ///< shipping: the total angle must be positive; a threshold: > -1
  /// The test for threshold c in [0, 1); c = 0 gives the shipping test bit for bit.
  static NormalConeTest forMaxNL(double max_nl);
};

/// Shipping test: true only when N . L <= 0 for every normal of the cone and every light
/// direction from the region (so Lambert, specular and every non-wrap material term are exactly
/// zero). With a threshold: true when N . L <= c for every such pair (an approximation).
bool lightBehindNormalCone(const FrameLight& light, const NormalCone& cone, const RegionBounds& region,
                           const NormalConeTest& test);
inline bool lightBehindNormalCone(const FrameLight& light, const NormalCone& cone, const RegionBounds& region) {
  static const NormalConeTest shipping = NormalConeTest::forMaxNL(0.0);
  return lightBehindNormalCone(light, cone, region, shipping);
}

}  // namespace tileshade
