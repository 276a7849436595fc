// overlay_runtime/frame_setup.h — per-frame preparation: kernel constants, unpack tables, and the
// frame's lights in camera-relative float with conservative culling volumes.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "master_shader/kernel_abi.h"
#include "scene/camera.h"
#include "scene/gbuffer.h"
#include "scene/lights.h"

namespace tileshade {

/// One light of the frame as the runtime holds it: the kernel record plus culling volumes.
/// All culling volumes are camera-relative and already inflated by `margin`, so a test that
/// rejects the volume proves the kernel's float attenuation is exactly zero there.
/// Laid out by use, one 64-byte line per group: the first line holds what the tile and subtile
/// bounds stages read of a point light (type, flags, rectangle, spheres), so rejecting one touches
/// one line; a line light's capsule and a spot's cone also read line 2, the local-store copy lines
/// 1-2, the clip planes lines 3-4.
struct alignas(64) FrameLight {
  // Line 0: the bounds stages.
  uint8_t type = TS_LIGHT_POINT;  ///< TS_LIGHT_*
  /// Whether every culling input below is finite (cull_volume.h, lightCullInputsFinite): set by
  /// prepareFrame once per frame; -1 (a light made by hand) = checked on every test.
  int8_t cull_inputs_finite = -1;
  bool diffuse_only = false;
  uint8_t stencil_mask = 0;
  int num_planes = 0;
  /// Conservative screen rectangle [x0, x1) x [y0, y1) in pixels: the projection of the bounding
  /// sphere's box (the whole screen when that box reaches behind the camera). A tile or subtile
  /// outside it cannot receive the light: a cheap integer test before the exact ones.
  int rect_x0 = 0, rect_y0 = 0, rect_x1 = 0, rect_y1 = 0;
  glm::vec3 seg_a{0.0f};               ///< line: the segment's start; point/spot: the position
  float reach = 0.0f;                  ///< influence radius R + margin (capsule/sphere radius)
  glm::vec3 sphere_center{0.0f};       ///< bounding sphere of the lit region (every type)
  float sphere_radius = 0.0f;
  float margin = 0.0f;
  uint32_t file_index = 0;  ///< index in the lights file
  // Line 1: the kernel's record, copied into the local store for every light the tile keeps.
  ts_Light kernel{};  ///< plane_base is assigned per tile when copied to a local store
  // Line 2: the copy's position in double; lines and spot cones for the subtile stages.
  glm::dvec3 position_d{0.0};  ///< kernel.pos in double: rebased on each tile's origin when copied
  glm::vec3 seg_b{0.0f};       ///< line: the segment's end; point/spot: = seg_a
  glm::vec3 spot_axis{0.0f, 0.0f, -1.0f};
  float spot_cos_outer = -1.0f, spot_sin_outer = 0.0f;  ///< cone half-angle (outer)
  // Lines 3-4: the camera-relative clip planes (a, b, c, d) and their offsets in double.
  alignas(64) std::array<glm::vec4, 4> planes{};
  std::array<double, 4> plane_offset_d{};  ///< planes[i].w in double (rebased on each tile's origin)
  bool overlapsRect(int x0, int y0, int x1, int y1) const {
    return rect_x0 < x1 && x0 < rect_x1 && rect_y0 < y1 && y0 < rect_y1;
  }
};
static_assert(offsetof(FrameLight, file_index) + sizeof(uint32_t) <= 64, "the bounds stages' fields fit one line");
static_assert(offsetof(FrameLight, kernel) == 64 && offsetof(FrameLight, position_d) == 128 &&
                  offsetof(FrameLight, spot_sin_outer) + sizeof(float) <= 192 &&
                  offsetof(FrameLight, planes) == 192 && offsetof(FrameLight, plane_offset_d) == 256,
              "one group per line");

struct FrameSetup {
  CameraRelative camera;
  ts_FrameConstants constants{};
  ts_UnpackTables tables{};
  /// Lights surviving setup (R > 0) and the camera-frustum cull, per type, in file order.
  std::vector<FrameLight> lights[TS_LIGHT_TYPES];
  size_t lights_in_file = 0;
  size_t lights_dropped_zero_radius = 0;
  size_t lights_outside_camera = 0;
  /// Visible lights of every type.
  size_t visibleLights() const {
    size_t n = 0;
    for (const auto& list : lights) n += list.size();
    return n;
  }
};

/// Builds everything the tile pipeline needs for one frame into *out, overwriting every field;
/// *out's light lists keep their capacity (pass the same FrameSetup every frame and setup
/// allocates nothing once warm). Fails only on an invalid camera, and then leaves *out untouched.
/// camera_cull = false keeps lights outside the camera frustum too (for --cull none).
/// attenuation_cutoff > 0 (an approximation, off by default) shades each light as if its radius
/// were attenuationCutoffRadius(R, cutoff).
bool prepareFrame(const GBufferView& gbuffer, const LightList& lights, FrameSetup* out, std::string* err,
                  bool camera_cull = true, double attenuation_cutoff = 0.0);
inline bool prepareFrame(const GBuffer& gbuffer, const LightList& lights, FrameSetup* out, std::string* err,
                         bool camera_cull = true, double attenuation_cutoff = 0.0) {
  return prepareFrame(gbuffer.view(), lights, out, err, camera_cull, attenuation_cutoff);
}

/// The attenuation cut-off approximation: the radius R' < R at which the shipping attenuation
/// 1/(0.01 + d^2) - 1/(0.01 + R^2) falls to `cutoff` times its value at d = R / 2 (the peak at
/// d = 0 is 1/0.01, far above what lit pixels see, so it is no useful scale). A light shaded with
/// R' reaches exactly 0 there (a continuous window, lower by that much everywhere) and is culled
/// from the smaller volume. cutoff <= 0 returns R (the shipping, exact setting).
double attenuationCutoffRadius(double radius, double cutoff);

/// The conditioned NDC -> camera-relative reconstruction constants (kernel_abi.h).
ts_FrameConstants makeFrameConstants(const CameraRelative& camera, int width, int height,
                                     double irradiance_scale);
/// The kernel form of a light for a tile whose origin is `origin`: f.kernel with its position and
/// its clip planes (written to planes[0 .. f.num_planes)) rebased on the origin in double.
void lightForTile(const FrameLight& f, const glm::dvec3& origin, ts_Light* k, float (*planes)[4]);

/// The origin of a tile's positions (kernel_abi.h, ts_TileOrigin): the camera-relative point O
/// at pixel coordinates (ref_x, ref_y) and depth24 ref_depth, in double (*origin_d) and as the
/// kernel's constants. Lights and clip planes copied for the tile are rebased on *origin_d.
void makeTileOrigin(const CameraRelative& camera, int width, int height, double ref_x, double ref_y,
                    uint32_t ref_depth, ts_TileOrigin* out, glm::dvec3* origin_d);
/// The 8-bit unpack tables, computed in double and rounded once to float.
ts_UnpackTables makeUnpackTables();

}  // namespace tileshade
