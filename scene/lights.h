// scene/lights.h — the frame's light list (SPEC 3.2) and its validating JSON reader/writer.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace tileshade {

/// One enumerator per row of master_shader/light_types.def (the kernel's TS_LIGHT_* ids).
enum class LightType : uint8_t {
#define TS_LIGHT_TYPE(Name, UPPER, Id, Feature, json, Desc) Name = Id,
#include "master_shader/light_types.def"
};
/// The lights JSON "type" name of a light type ("point"), and the type of a name.
const char* lightTypeName(LightType type);
bool parseLightTypeName(std::string_view name, LightType* out);

/// Limits enforced by the reader (documented in docs/formats.md).
constexpr int kMaxClipPlanes = 4;
constexpr size_t kMaxLights = 65536;
constexpr double kMaxLightRadius = 1.0e6;
constexpr double kMaxLightIntensity = 1.0e8;
constexpr double kMaxCoordinate = 1.0e9;

/// One light exactly as the file describes it, in world space, after validation.
struct Light {
  LightType type = LightType::Point;
  glm::dvec3 position{0.0};   ///< point and spot: position; line: start
  glm::dvec3 end{0.0};        ///< line: end
  glm::dvec3 direction{0.0, 0.0, -1.0};  ///< spot: unit axis (normalised by the reader)
  double inner_angle_deg = 0.0;  ///< spot half-angle where the falloff starts
  double outer_angle_deg = 0.0;  ///< spot half-angle where the light reaches zero
  glm::dvec3 color{1.0};
  double intensity = 1.0;
  double radius = 1.0;  ///< influence radius: attenuation is exactly zero at and beyond it
  bool diffuse_only = false;
  int num_clip_planes = 0;
  glm::dvec4 clip_planes[kMaxClipPlanes];  ///< (a,b,c,d): lit where a x + b y + c z + d >= 0
  uint8_t stencil_mask = 0;                ///< 0: no masking; else lit where stencil & mask != 0
};

struct LightList {
  std::vector<Light> lights;
};

/// A spot axis of any finite, non-zero length as a unit vector (a unit one is kept bit for bit);
/// false when it is zero (or not finite).
bool normaliseSpotDirection(const glm::dvec3& direction, glm::dvec3* out);

/// Parses and validates a lights document. `name` is used in error messages (usually the path).
/// Errors read "<name>: light <i>: field '<f>': <problem>" or "<name>: <problem>".
bool parseLightsJson(std::string_view text, const std::string& name, LightList* out,
                     std::string* err);
/// Reads a lights JSON file (size-capped) and parses it.
bool readLightsJson(const std::string& path, LightList* out, std::string* err);
/// Serialises lights; every field is written so the file round-trips exactly (17 digits).
std::string lightsToJson(const LightList& lights);
/// Writes lightsToJson() through a temporary file renamed on success.
bool writeLightsJson(const std::string& path, const LightList& lights, std::string* err);

}  // namespace tileshade
