// scene_import/camera_framing.cpp — --camera parsing, orbit and interior view paths, near/far from bounds.
#include "scene_import/camera_framing.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene/camera.h"

namespace tileshade::import {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

bool parseCameraSpec(const std::string& text, ViewCamera* out, std::string* err) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    double d = 0;
    try {
      d = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    while (used < item.size() && item[used] == ' ') ++used;
    if (item.empty() || used != item.size() || !std::isfinite(d)) {
      *err = "--camera: '" + item + "' is not a finite number (expected eye,target,up,fov = 10 numbers)";
      return false;
    }
    v.push_back(d);
  }
  if (v.size() != 10) {
    *err = "--camera: expected 10 numbers ex,ey,ez,tx,ty,tz,ux,uy,uz,fov (got " + std::to_string(v.size()) + ")";
    return false;
  }
  ViewCamera c{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, v[9]};
  const glm::dvec3 d = c.target - c.eye;
  if (!(glm::length(d) > 0)) {
    *err = "--camera: eye and target coincide";
    return false;
  }
  if (!(glm::length(glm::cross(glm::normalize(d), c.up)) > 1e-6)) {
    *err = "--camera: up is zero or parallel to the view direction";
    return false;
  }
  if (!(c.vertical_fov_deg >= 1 && c.vertical_fov_deg <= 170)) {
    *err = "--camera: fov must be in [1, 170] degrees";
    return false;
  }
  *out = c;
  return true;
}

std::vector<ViewCamera> framedViews(const glm::dvec3& lo, const glm::dvec3& hi, int count, ViewPath path,
                                    double aspect) {
  const glm::dvec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const double radius = glm::length(h);
  std::vector<ViewCamera> views;
  constexpr double kFov = 50.0;
  for (int i = 0; i < count; ++i) {
    const double a = glm::radians(35.0) + 2.0 * kPi * double(i) / double(std::max(count, 1));
    ViewCamera v;
    v.vertical_fov_deg = kFov;
    if (path == ViewPath::Orbit) {
      // Distance at which the bounding sphere fits the narrower field of view.
      const double half = glm::radians(kFov * 0.5);
      const double half_narrow = std::min(half, std::atan(std::tan(half) * aspect));
      const double dist = radius / std::sin(half_narrow);
      const double el = glm::radians(25.0);
      v.eye = c + dist * glm::dvec3(std::cos(el) * std::cos(a), std::sin(el), std::cos(el) * std::sin(a));
      v.target = c;
    } else {
      v.vertical_fov_deg = 60.0;
      v.eye = c + glm::dvec3(0.6 * h.x * std::cos(a), -0.55 * h.y, 0.6 * h.z * std::sin(a));
      v.target = c + glm::dvec3(-0.4 * h.x * std::cos(a), -0.35 * h.y, -0.4 * h.z * std::sin(a));
    }
    v.up = glm::dvec3(0, 1, 0);
    views.push_back(v);
  }
  return views;
}

Camera viewMatrices(const ViewCamera& v, const glm::dvec3& lo, const glm::dvec3& hi, double aspect,
                    double* z_near, double* z_far) {
  double far = 0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
    far = std::max(far, glm::length(corner - v.eye));
  }
  const double diag = glm::length(hi - lo);
  far = far * 1.01 + 1e-6 * diag;
  const double near = std::max(far * 1e-4, 1e-9);
  *z_near = near;
  *z_far = far;
  return makePerspectiveCamera(v.eye, v.target, v.up, v.vertical_fov_deg, aspect, near, far);
}

}  // namespace tileshade::import
