// scene_import/camera_framing.h — the import camera: from the model, from --camera, or framed from the bounds.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/gbuffer.h"
#include "scene_import/model.h"

namespace tileshade::import {

struct ViewCamera {
  glm::dvec3 eye{0.0}, target{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};
  double vertical_fov_deg = 60.0;
};

/// How --views K places its cameras.
enum class ViewPath { Orbit, Inside };

/// Parses "ex,ey,ez,tx,ty,tz,ux,uy,uz,fov" (10 finite numbers, eye != target, up not parallel
/// to the view direction, 1 <= fov <= 170).
bool parseCameraSpec(const std::string& text, ViewCamera* out, std::string* err);

/// K views: Orbit circles the bounds from outside at 25 degrees elevation, looking at the centre;
/// Inside walks an ellipse within the bounds (for interiors such as Sponza's atrium) looking across.
std::vector<ViewCamera> framedViews(const glm::dvec3& lo, const glm::dvec3& hi, int count, ViewPath path,
                                    double aspect);

/// The frame's matrices: near and far planes enclose the bounds as seen from the eye (far = the
/// farthest corner, near = far / 10^4 but never beyond the closest approach).
Camera viewMatrices(const ViewCamera& v, const glm::dvec3& lo, const glm::dvec3& hi, double aspect,
                    double* z_near, double* z_far);

}  // namespace tileshade::import
