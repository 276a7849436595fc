// scene_import/model_validation.cpp — finiteness, size limits and degenerate triangles of a model.
#include "scene_import/model_validation.h"

#include <cmath>

namespace tileshade::import {

namespace {

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite2(const glm::vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

std::string vecText(const glm::vec3& v) {
  return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

}  // namespace

bool validateModel(Model* model, std::string* err) {
  const std::string& path = model->path;
  if (model->triangles.empty()) {
    *err = path + ": the model has no triangles";
    return false;
  }
  if (model->triangles.size() > kMaxModelTriangles) {
    *err = path + ": too many triangles: " + std::to_string(model->triangles.size()) + " (at most " +
           std::to_string(kMaxModelTriangles) + ")";
    return false;
  }
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (size_t t = 0; t < model->triangles.size(); ++t) {
    Triangle& tri = model->triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (!finite3(tri.p[k])) {
        *err = path + ": triangle " + std::to_string(t) + ": vertex position is not finite " + vecText(tri.p[k]);
        return false;
      }
      for (int a = 0; a < 3; ++a)
        if (std::fabs(tri.p[k][a]) > kMaxModelCoordinate) {
          *err = path + ": triangle " + std::to_string(t) + ": vertex coordinate " + std::to_string(tri.p[k][a]) +
                 " is absurdly large (|x| at most 1e7)";
          return false;
        }
      // Non-finite normals or UVs are repaired rather than rejected: they cannot move geometry.
      if (!finite3(tri.n[k])) tri.n[k] = glm::vec3(0.0f);
      if (!finite2(tri.uv[k])) tri.uv[k] = glm::vec2(0.0f);
      lo = glm::min(lo, glm::dvec3(tri.p[k]));
      hi = glm::max(hi, glm::dvec3(tri.p[k]));
    }
    if (tri.material < 0 || size_t(tri.material) >= model->materials.size()) {
      *err = path + ": triangle " + std::to_string(t) + ": material index " + std::to_string(tri.material) +
             " out of range (" + std::to_string(model->materials.size()) + " materials)";
      return false;
    }
  }
  const double diag = glm::length(hi - lo);
  if (!(diag > 0.0)) {
    *err = path + ": the model has zero size (all vertices coincide)";
    return false;
  }
  // Degenerate: area negligible against the model's size (collinear or coincident corners).
  const double min_area2 = std::pow(diag * 1e-9, 4);
  std::vector<Triangle> kept;
  std::vector<int> kept_group;
  kept.reserve(model->triangles.size());
  const bool groups = model->triangle_group.size() == model->triangles.size();
  size_t degenerate = 0, first = 0;
  for (size_t t = 0; t < model->triangles.size(); ++t) {
    const Triangle& tri = model->triangles[t];
    const glm::dvec3 c = glm::cross(glm::dvec3(tri.p[1]) - glm::dvec3(tri.p[0]), glm::dvec3(tri.p[2]) - glm::dvec3(tri.p[0]));
    if (glm::dot(c, c) <= min_area2) {
      if (degenerate++ == 0) first = t;
      continue;
    }
    kept.push_back(tri);
    if (groups) kept_group.push_back(model->triangle_group[t]);
  }
  if (degenerate > 0) {
    const double fraction = double(degenerate) / double(model->triangles.size());
    if (fraction > kMaxDegenerateFraction) {
      *err = path + ": " + std::to_string(degenerate) + " of " + std::to_string(model->triangles.size()) +
             " triangles are degenerate (zero area; first: triangle " + std::to_string(first) +
             "): more than 1% means the model is broken";
      return false;
    }
    model->warnings.push_back(path + ": dropped " + std::to_string(degenerate) +
                              " degenerate (zero-area) triangle(s); first: triangle " + std::to_string(first));
    model->triangles = std::move(kept);
    if (groups) model->triangle_group = std::move(kept_group);
  }
  model->bounds_lo = lo;
  model->bounds_hi = hi;
  return true;
}

}  // namespace tileshade::import
