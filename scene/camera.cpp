// scene/camera.cpp — depth convention, NDC <-> camera-relative world, perspective cameras.
#include "scene/camera.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace tileshade {

static bool allFinite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

bool makeCameraRelative(const Camera& camera, CameraRelative* out, std::string* err) {
  if (!allFinite(camera.world_to_camera) || !allFinite(camera.world_to_ndc)) {
    *err = "camera matrix has a non-finite element";
    return false;
  }
  const double det_c = glm::determinant(camera.world_to_camera);
  const double det_p = glm::determinant(camera.world_to_ndc);
  if (!(std::fabs(det_c) > 1e-300) || !(std::fabs(det_p) > 1e-300) || !std::isfinite(det_c) ||
      !std::isfinite(det_p)) {
    *err = "camera matrix (worldToCamera or worldToNDC) is not invertible";
    return false;
  }
  const glm::dmat4 camera_to_world = glm::inverse(camera.world_to_camera);
  const glm::dvec4 eye = camera_to_world * glm::dvec4(0, 0, 0, 1);
  if (!(std::fabs(eye.w) > 0)) {
    *err = "worldToCamera does not map a finite camera position";
    return false;
  }
  out->position = glm::dvec3(eye) / eye.w;
  const glm::dmat4 ndc_to_world = glm::inverse(camera.world_to_ndc);
  out->ndc_to_relative = glm::translate(glm::dmat4(1.0), -out->position) * ndc_to_world;
  out->relative_to_ndc = camera.world_to_ndc * glm::translate(glm::dmat4(1.0), out->position);
  if (!allFinite(out->ndc_to_relative)) {
    *err = "worldToNDC inverse is not finite";
    return false;
  }
  return true;
}

glm::dvec3 pixelToNdc(int px, int py, int width, int height, uint32_t depth24) {
  return glm::dvec3(2.0 * (px + 0.5) / width - 1.0, 1.0 - 2.0 * (py + 0.5) / height,
                    double(depth24) / kDepth24Scale);
}

glm::dvec3 reconstructPosition(const CameraRelative& cam, int px, int py, int width, int height,
                               uint32_t depth24) {
  const glm::dvec4 h = cam.ndc_to_relative * glm::dvec4(pixelToNdc(px, py, width, height, depth24), 1.0);
  return glm::dvec3(h) / h.w;
}

uint32_t encodeDepth24(const glm::dmat4& world_to_ndc, const glm::dvec3& world_point) {
  const glm::dvec4 clip = world_to_ndc * glm::dvec4(world_point, 1.0);
  double z = clip.z / clip.w;
  if (!(z > 0.0)) z = 0.0;
  double d = std::nearbyint(z * kDepth24Scale);
  if (!(d < double(kMaxGeometryDepth24))) d = double(kMaxGeometryDepth24);
  return uint32_t(d);
}

Camera makePerspectiveCamera(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                             double vertical_fov_deg, double aspect, double z_near, double z_far) {
  Camera cam;
  cam.world_to_camera = glm::lookAtRH(eye, target, up);
  // perspectiveRH_ZO: right-handed, depth range [0, 1] with 0 at the near plane.
  const glm::dmat4 proj = glm::perspectiveRH_ZO(glm::radians(vertical_fov_deg), aspect, z_near, z_far);
  cam.world_to_ndc = proj * cam.world_to_camera;
  return cam;
}

}  // namespace tileshade
