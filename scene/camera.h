// scene/camera.h — the depth convention and position reconstruction in camera-relative space.
#pragma once
#include <cstdint>
#include <string>

#include "scene/gbuffer.h"

namespace tileshade {

/// depth24 of the far plane's last lit value; 0xFFFFFF is sky.
constexpr uint32_t kMaxGeometryDepth24 = 0xFFFFFEu;
constexpr double kDepth24Scale = 16777215.0;  ///< z_ndc = depth24 / kDepth24Scale

/// What the shaders need of the camera, in double: NDC -> camera-relative world.
struct CameraRelative {
  glm::dmat4 ndc_to_relative{1.0};  ///< inverse(worldToNDC) followed by translate(-position)
  glm::dmat4 relative_to_ndc{0.0};  ///< its inverse (camera-relative world -> clip); 0 = not set
  glm::dvec3 position{0.0};         ///< camera position in world space
};

/// Fails (with *err) when a matrix is not finite or not invertible.
bool makeCameraRelative(const Camera& camera, CameraRelative* out, std::string* err);

/// NDC of a pixel centre: x right in [-1, 1], y up (row 0 at y = +1), z = depth24 / (2^24 - 1).
glm::dvec3 pixelToNdc(int px, int py, int width, int height, uint32_t depth24);

/// Camera-relative world position of a pixel centre at the given depth.
glm::dvec3 reconstructPosition(const CameraRelative& cam, int px, int py, int width, int height,
                               uint32_t depth24);

/// depth24 for a camera-relative/world point: round(z_ndc * (2^24 - 1)), clamped to
/// [0, kMaxGeometryDepth24] so geometry is never mistaken for sky.
uint32_t encodeDepth24(const glm::dmat4& world_to_ndc, const glm::dvec3& world_point);

/// A right-handed look-at camera (camera looks down -z, y up) with a D3D-style [0, 1] depth range.
Camera makePerspectiveCamera(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                             double vertical_fov_deg, double aspect, double z_near, double z_far);

}  // namespace tileshade
