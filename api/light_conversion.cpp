// api/light_conversion.cpp — public lights to the runtime's, with the lights JSON reader's checks.
#include "api/light_conversion.h"

#include <cmath>
#include <cstdio>

namespace tileshade::api {

namespace {

/// Collects the first problem of one light as "light <i>: field '<f>': <problem>".
class LightCheck {
 public:
  LightCheck(size_t index, std::string* error) : index_(index), error_(error) {}
  bool ok() const { return ok_; }
  double scalar(const char* field, double v, double lo, double hi) {
    if (ok_ && !(std::isfinite(v) && v >= lo && v <= hi))
      fail(field, "must be a finite number in [" + number(lo) + ", " + number(hi) + "] (got " + number(v) + ")");
    return v;
  }
  glm::dvec3 vec3(const char* field, const double (&v)[3], double lo, double hi) {
    for (double c : v) scalar(field, c, lo, hi);
    return glm::dvec3(v[0], v[1], v[2]);
  }
  void fail(const char* field, const std::string& problem) {
    if (!ok_) return;
    ok_ = false;
    *error_ = "light " + std::to_string(index_) + ": field '" + field + "': " + problem;
  }

 private:
  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  size_t index_;
  std::string* error_;
  bool ok_ = true;
};

bool convertOne(const Light& in, size_t index, tileshade::Light* out, std::string* error) {
  LightCheck c(index, error);
  tileshade::Light& L = *out;
  L = tileshade::Light{};
  switch (in.type) {
    case LightType::Point: L.type = tileshade::LightType::Point; break;
    case LightType::Spot: L.type = tileshade::LightType::Spot; break;
    case LightType::Line: L.type = tileshade::LightType::Line; break;
    default: c.fail("type", "must be Point, Spot or Line (got " + std::to_string(int(in.type)) + ")");
  }
  L.position = c.vec3("position", in.position, -kMaxCoordinate, kMaxCoordinate);
  L.end = L.type == tileshade::LightType::Line ? c.vec3("end", in.end, -kMaxCoordinate, kMaxCoordinate) : L.position;
  if (L.type == tileshade::LightType::Spot) {
    const glm::dvec3 d = c.vec3("direction", in.direction, -HUGE_VAL, HUGE_VAL);
    if (c.ok() && !normaliseSpotDirection(d, &L.direction)) c.fail("direction", "must not be zero-length");
    L.inner_angle_deg = c.scalar("inner_angle_deg", in.inner_angle_deg, 0.0, 180.0);
    L.outer_angle_deg = c.scalar("outer_angle_deg", in.outer_angle_deg, 0.0, 180.0);
  }
  L.color = c.vec3("color", in.color, 0.0, kMaxLightIntensity);
  L.intensity = c.scalar("intensity", in.intensity, 0.0, kMaxLightIntensity);
  L.radius = c.scalar("radius", in.radius, 0.0, kMaxLightRadius);
  L.diffuse_only = in.diffuse_only;
  if (c.ok() && !(in.num_clip_planes >= 0 && in.num_clip_planes <= kMaxClipPlanes))
    c.fail("num_clip_planes", "must be 0.." + std::to_string(kMaxClipPlanes) + " (got " +
                                  std::to_string(in.num_clip_planes) + ")");
  for (int p = 0; c.ok() && p < in.num_clip_planes; ++p) {
    const double(&pl)[4] = in.clip_planes[p];
    for (double v : pl) c.scalar("clip_planes", v, -kMaxCoordinate, kMaxCoordinate);
    if (c.ok() && pl[0] == 0.0 && pl[1] == 0.0 && pl[2] == 0.0)
      c.fail("clip_planes", "plane " + std::to_string(p) + ": normal (a, b, c) must not be zero");
    L.clip_planes[p] = glm::dvec4(pl[0], pl[1], pl[2], pl[3]);
  }
  L.num_clip_planes = c.ok() ? in.num_clip_planes : 0;
  L.stencil_mask = in.stencil_mask;
  return c.ok();
}

void copy3(const glm::dvec3& v, double (&out)[3]) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

}  // namespace

bool convertLights(std::span<const Light> lights, LightList* out, std::string* error) {
  if (lights.size() > kMaxLights) {
    *error = "too many lights: " + std::to_string(lights.size()) + " (at most " + std::to_string(kMaxLights) + ")";
    return false;
  }
  out->lights.resize(lights.size());
  for (size_t i = 0; i < lights.size(); ++i)
    if (!convertOne(lights[i], i, &out->lights[i], error)) return false;
  return true;
}

Light publicLight(const tileshade::Light& in) {
  Light L;
  L.type = in.type == tileshade::LightType::Spot ? LightType::Spot
           : in.type == tileshade::LightType::Line ? LightType::Line
                                                   : LightType::Point;
  copy3(in.position, L.position);
  copy3(in.end, L.end);
  copy3(in.direction, L.direction);
  L.inner_angle_deg = in.inner_angle_deg;
  L.outer_angle_deg = in.outer_angle_deg;
  copy3(in.color, L.color);
  L.intensity = in.intensity;
  L.radius = in.radius;
  L.diffuse_only = in.diffuse_only;
  L.num_clip_planes = in.num_clip_planes;
  for (int p = 0; p < in.num_clip_planes; ++p)
    for (int k = 0; k < 4; ++k) L.clip_planes[p][k] = in.clip_planes[p][k];
  L.stencil_mask = in.stencil_mask;
  return L;
}

}  // namespace tileshade::api
