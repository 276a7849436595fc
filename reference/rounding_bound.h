// reference/rounding_bound.h — the per-pixel error bound of the float kernel's light-vector rounding (issue 11, docs/error_report.md).
#pragma once
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "reference/reference_shader.h"
#include "scene/camera.h"

namespace tileshade {

/// gamma of the light-vector bound: the kernel's light vector (float, positions relative to the
/// tile origin O) is within gamma 2^-24 max(|P - O|, |A - O| + |B - A|) of the exact one per
/// component: at most 10 roundings relative to |P - O| (the reconstruction of P - O) plus 5
/// relative to |A - O| + |B - A| (the light's point and the closest point of a line), 15 <= 16
/// (docs/error_report.md, "The seed-11 pixel"; 2.4 |P - O| measured there).
constexpr double kLightVectorGamma = 16.0;

/// The kernel's tile origin of pixel (x, y), camera-relative: the centre of its 64x64 tile at the
/// nearest depth the tile holds (kernel_abi.h, ts_TileOrigin; overlay_runtime/tile_worker.cpp).
/// False for an all-sky tile.
bool kernelTileOrigin(const GBuffer& gbuffer, const CameraRelative& camera, int x, int y, glm::dvec3* origin);

/// Per channel: how far the pixel's radiance can move when every light's vector moves by its
/// rounding delta_i = gamma 2^-24 max(|P - O|, |A_i - O| + |B_i - A_i|): sqrt(3) times the sum over
/// lights of the largest change of that light's contribution when its position moves by delta_i
/// along +-x, +-y or +-z (first order: the change of a differentiable term along any direction of
/// length delta is at most sqrt(3) times its largest axis change). Large only where a light is very
/// close to the surface (|dL| ~ delta / d) at grazing incidence or under a sharp lobe.
glm::dvec3 lightVectorRoundingBound(const GBuffer& gbuffer, const LightList& lights, int x, int y,
                                    const ReferenceOptions& options, double gamma = kLightVectorGamma);

/// Test against reference, pixel by pixel and channel by channel (pixels whose reference max(R,G,B)
/// is at least the compare floor): a channel passes when |t - r| <= target max(|r|, floor); one
/// that does not is "conditioned" and must be within that plus lightVectorRoundingBound.
struct RoundingBoundCheck {
  uint64_t pixels = 0;        ///< pixels compared
  uint64_t conditioned = 0;   ///< pixels with a channel beyond the target
  uint64_t beyond_bound = 0;  ///< pixels with a channel beyond target + bound (an error)
  int worst_x = -1, worst_y = -1;  ///< the conditioned pixel nearest its bound
  double worst_ratio = 0;          ///< its |t - r| / (target max(|r|, floor) + bound)
};
bool checkRoundingBound(const GBuffer& gbuffer, const LightList& lights, const HdrImage& reference,
                        const HdrImage& test, double target, const ReferenceOptions& options,
                        RoundingBoundCheck* out, std::string* err);

}  // namespace tileshade
