// tests/support/synthetic_scene.h — small synthetic G-buffers, byte packing and lights for tests.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>

#include <glm/glm.hpp>

#include "scene/gbuffer.h"
#include "scene/light_builders.h"
#include "scene/camera.h"
#include "scene/lights.h"

// Everything here is written from SPEC 3.1 / docs/shading.md directly (not from the reference
// shader), so tests can use the decode helpers to derive expected values independently.
namespace tileshade::test {

// ---- Byte packing (SPEC 3.1: byte 0 = bits 0-7 ... byte 3 = bits 24-31) --------------------------
constexpr uint32_t packBytes(uint8_t b0, uint8_t b1, uint8_t b2, uint8_t b3) {
  return uint32_t(b0) | uint32_t(b1) << 8 | uint32_t(b2) << 16 | uint32_t(b3) << 24;
}
constexpr uint8_t byteOf(uint32_t word, int i) { return uint8_t(word >> (8 * i)); }
/// Z24S8 word: depth24 << 8 | stencil.
constexpr uint32_t packZ(uint32_t depth24, uint8_t stencil) { return (depth24 & 0xFFFFFFu) << 8 | stencil; }
/// The smallest sky word (depth24 = 0xFFFFFF, stencil 0).
constexpr uint32_t kSkyZ = 0xFFFFFF00u;

/// round(saturate(x) * 255).
uint8_t encodeUnorm8(double x);
/// One unorm8 normal component: round((c * 0.5 + 0.5) * 255), c clamped to [-1, 1].
uint8_t encodeNormalComponent(double c);
/// Normalises n, then encodes each component.
glm::u8vec3 encodeNormal(const glm::dvec3& n);
/// normalize(b / 255 * 2 - 1): the unit normal a shader sees for these bytes.
glm::dvec3 decodeNormal(const glm::u8vec3& bytes);
/// sRGB byte -> linear (IEC 61966-2-1 piecewise curve).
double decodeSrgb(uint8_t byte);
/// Linear albedo of three sRGB bytes.
glm::dvec3 decodeAlbedo(const glm::u8vec3& bytes);

// ---- One pixel's contents -------------------------------------------------------------------------
struct SurfaceSample {
  bool sky = false;                 ///< written as kSkyZ; every other field ignored
  glm::dvec3 position{0.0};         ///< world space; encoded with encodeDepth24
  glm::u8vec3 normal{128, 128, 255};  ///< GB0 bytes 0..2 (see encodeNormal)
  uint8_t smoothness = 0;           ///< GB0 byte 3: n = 2^(1 + 10 b/255)
  glm::u8vec3 albedo{255, 255, 255};  ///< GB1 bytes 0..2, sRGB
  uint8_t specular_albedo = 0;      ///< GB1 byte 3, linear
  uint8_t sky_visibility = 255;     ///< GB2 byte 0
  uint8_t envmap_id = 0;            ///< GB2 byte 1
  uint8_t material_param = 0;       ///< GB2 byte 2
  uint8_t material_id = 0;          ///< GB2 byte 3
  glm::u8vec3 irradiance{0, 0, 0};  ///< GB3 bytes 0..2 (times irradianceScale)
  uint8_t stencil = 0;              ///< Z byte 0
};

uint32_t packGB0(const SurfaceSample& s);
uint32_t packGB1(const SurfaceSample& s);
uint32_t packGB2(const SurfaceSample& s);
uint32_t packGB3(const SurfaceSample& s);

// ---- G-buffers ------------------------------------------------------------------------------------
/// A w x h G-buffer, every pixel sky, with the given camera (does not need GBuffer::resize).
GBuffer makeGBuffer(int width, int height, const Camera& camera, double irradiance_scale = 1.0);
/// Writes one pixel (Z via encodeDepth24 of s.position and the camera's worldToNDC).
void writePixel(GBuffer* g, int x, int y, const SurfaceSample& s);

/// A world-space ray through a pixel centre (origin: the camera position; dir: unit).
struct Ray {
  glm::dvec3 origin{0.0};
  glm::dvec3 dir{0.0, 0.0, -1.0};
};
Ray pixelRay(const Camera& camera, int x, int y, int width, int height);
/// The hit of the ray with the plane through `point` with normal `normal` (t > 0), if any.
std::optional<glm::dvec3> intersectPlane(const Ray& ray, const glm::dvec3& point, const glm::dvec3& normal);

/// Fills every pixel from a callback given the pixel and its world-space ray.
using PixelFn = std::function<SurfaceSample(int x, int y, const Ray& ray)>;
void fillGBuffer(GBuffer* g, const PixelFn& fn);

/// A camera looking at an infinite plane; every pixel that hits it gets `material` with the
/// plane's normal encoded (unless keep_material_normal) and the hit point as position.
struct PlaneSceneParams {
  int width = 32;
  int height = 24;
  glm::dvec3 eye{0.0, 0.0, 5.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fov_deg = 60.0;
  double z_near = 0.1;
  double z_far = 100.0;
  glm::dvec3 plane_point{0.0, 0.0, 0.0};
  glm::dvec3 plane_normal{0.0, 0.0, 1.0};
  SurfaceSample material{};
  bool keep_material_normal = false;
  double irradiance_scale = 1.0;
};
GBuffer makePlaneGBuffer(const PlaneSceneParams& p);

// ---- What the shader sees -------------------------------------------------------------------------
/// Camera position in world space (inverse worldToCamera applied to the origin).
glm::dvec3 cameraPosition(const Camera& camera);
/// The camera-relative position the shaders reconstruct for a pixel (scene/camera.h).
glm::dvec3 pixelPositionRelative(const GBuffer& g, int x, int y);
/// pixelPositionRelative + camera position.
glm::dvec3 pixelPositionWorld(const GBuffer& g, int x, int y);

// ---- Lights ---------------------------------------------------------------------------------------
// makePointLight, makeSpotLight, makeLineLight come from scene/light_builders.h.
/// A light list of one light.
LightList single(const Light& light);

}  // namespace tileshade::test
