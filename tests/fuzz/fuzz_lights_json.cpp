// tests/fuzz/fuzz_lights_json.cpp — libFuzzer harness for the lights JSON reader (parseLightsJson).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "scene/lights.h"

namespace {

using tileshade::Light;

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
bool within(const glm::dvec3& v, double lo, double hi) {
  return within(v.x, lo, hi) && within(v.y, lo, hi) && within(v.z, lo, hi);
}

/// What SPEC.md section 3.2-3.3 lets the reader accept: finite values in their documented ranges.
/// A radius of 0 is valid (the light reaches nothing, hard case 18); a negative one is not.
bool acceptable(const Light& l) {
  const double C = tileshade::kMaxCoordinate;
  return within(l.position, -C, C) && within(l.end, -C, C) && within(l.color, 0.0, tileshade::kMaxLightIntensity) &&
         within(l.intensity, 0.0, tileshade::kMaxLightIntensity) && within(l.radius, 0.0, tileshade::kMaxLightRadius) &&
         within(l.inner_angle_deg, 0.0, 180.0) && within(l.outer_angle_deg, 0.0, 180.0) &&
         std::fabs(glm::length(l.direction) - 1.0) < 1e-12 && l.num_clip_planes >= 0 &&
         l.num_clip_planes <= tileshade::kMaxClipPlanes;
}

/// The writer promises an exact round trip: every field, bit for bit up to the sign of zero.
bool same(const Light& a, const Light& b) {
  bool eq = a.type == b.type && a.position == b.position && a.end == b.end && a.direction == b.direction &&
            a.inner_angle_deg == b.inner_angle_deg && a.outer_angle_deg == b.outer_angle_deg && a.color == b.color &&
            a.intensity == b.intensity && a.radius == b.radius && a.diffuse_only == b.diffuse_only &&
            a.num_clip_planes == b.num_clip_planes && a.stencil_mask == b.stencil_mask;
  for (int p = 0; eq && p < a.num_clip_planes; ++p) eq = a.clip_planes[p] == b.clip_planes[p];
  return eq;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tileshade::LightList lights;
  std::string err;
  if (tileshade::parseLightsJson(text, "fuzz.json", &lights, &err)) {
    if (lights.lights.size() > tileshade::kMaxLights) __builtin_trap();
    for (const Light& l : lights.lights)
      if (!acceptable(l)) __builtin_trap();
    // What the reader accepted, the writer must write and the reader accept again, identically.
    tileshade::LightList again;
    if (!tileshade::parseLightsJson(tileshade::lightsToJson(lights), "again.json", &again, &err) ||
        again.lights.size() != lights.lights.size())
      __builtin_trap();
    for (size_t i = 0; i < lights.lights.size(); ++i)
      if (!same(lights.lights[i], again.lights[i])) __builtin_trap();
  } else if (err.empty()) {
    __builtin_trap();
  }
  return 0;
}
