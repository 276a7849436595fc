// tests/support/synthetic_scene.cpp — small synthetic G-buffers, byte packing and lights for tests.
#include "tests/support/synthetic_scene.h"

#include <algorithm>
#include <cmath>

#include "scene/camera.h"

namespace tileshade::test {

uint8_t encodeUnorm8(double x) {
  const double c = std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0);
  return uint8_t(std::lround(c * 255.0));
}

uint8_t encodeNormalComponent(double c) {
  const double v = std::clamp(std::isfinite(c) ? c : 0.0, -1.0, 1.0);
  return uint8_t(std::lround((v * 0.5 + 0.5) * 255.0));
}

glm::u8vec3 encodeNormal(const glm::dvec3& n) {
  const glm::dvec3 u = glm::normalize(n);
  return {encodeNormalComponent(u.x), encodeNormalComponent(u.y), encodeNormalComponent(u.z)};
}

glm::dvec3 decodeNormal(const glm::u8vec3& b) {
  const glm::dvec3 n(b.x / 255.0 * 2.0 - 1.0, b.y / 255.0 * 2.0 - 1.0, b.z / 255.0 * 2.0 - 1.0);
  return n / std::sqrt(glm::dot(n, n));
}

double decodeSrgb(uint8_t byte) {
  const double c = byte / 255.0;
  if (c <= 0.04045) return c / 12.92;
  return std::pow((c + 0.055) / 1.055, 2.4);
}

glm::dvec3 decodeAlbedo(const glm::u8vec3& b) { return {decodeSrgb(b.x), decodeSrgb(b.y), decodeSrgb(b.z)}; }

uint32_t packGB0(const SurfaceSample& s) { return packBytes(s.normal.x, s.normal.y, s.normal.z, s.smoothness); }
uint32_t packGB1(const SurfaceSample& s) {
  return packBytes(s.albedo.x, s.albedo.y, s.albedo.z, s.specular_albedo);
}
uint32_t packGB2(const SurfaceSample& s) {
  return packBytes(s.sky_visibility, s.envmap_id, s.material_param, s.material_id);
}
uint32_t packGB3(const SurfaceSample& s) { return packBytes(s.irradiance.x, s.irradiance.y, s.irradiance.z, 0); }

GBuffer makeGBuffer(int width, int height, const Camera& camera, double irradiance_scale) {
  GBuffer g;
  g.width = width;
  g.height = height;
  const size_t n = size_t(width) * size_t(height);
  g.gb0.assign(n, 0);
  g.gb1.assign(n, 0);
  g.gb2.assign(n, 0);
  g.gb3.assign(n, 0);
  g.z.assign(n, kSkyZ);
  g.camera = camera;
  g.irradiance_scale = irradiance_scale;
  return g;
}

void writePixel(GBuffer* g, int x, int y, const SurfaceSample& s) {
  const size_t i = g->index(x, y);
  if (s.sky) {
    g->gb0[i] = g->gb1[i] = g->gb2[i] = g->gb3[i] = 0;
    g->z[i] = kSkyZ;
    return;
  }
  g->gb0[i] = packGB0(s);
  g->gb1[i] = packGB1(s);
  g->gb2[i] = packGB2(s);
  g->gb3[i] = packGB3(s);
  g->z[i] = packZ(encodeDepth24(g->camera.world_to_ndc, s.position), s.stencil);
}

Ray pixelRay(const Camera& camera, int x, int y, int width, int height) {
  const glm::dmat4 inv = glm::inverse(camera.world_to_ndc);
  const double nx = 2.0 * (x + 0.5) / width - 1.0;
  const double ny = 1.0 - 2.0 * (y + 0.5) / height;
  const glm::dvec4 a = inv * glm::dvec4(nx, ny, 0.0, 1.0);
  const glm::dvec4 b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
  Ray r;
  r.origin = cameraPosition(camera);
  r.dir = glm::normalize(glm::dvec3(b) / b.w - glm::dvec3(a) / a.w);
  return r;
}

std::optional<glm::dvec3> intersectPlane(const Ray& ray, const glm::dvec3& point, const glm::dvec3& normal) {
  const double den = glm::dot(ray.dir, normal);
  if (!(std::fabs(den) > 1e-300)) return std::nullopt;
  const double t = glm::dot(point - ray.origin, normal) / den;
  if (!(t > 0.0)) return std::nullopt;
  return ray.origin + t * ray.dir;
}

void fillGBuffer(GBuffer* g, const PixelFn& fn) {
  for (int y = 0; y < g->height; ++y)
    for (int x = 0; x < g->width; ++x) writePixel(g, x, y, fn(x, y, pixelRay(g->camera, x, y, g->width, g->height)));
}

GBuffer makePlaneGBuffer(const PlaneSceneParams& p) {
  const Camera cam = makePerspectiveCamera(p.eye, p.target, p.up, p.fov_deg, double(p.width) / p.height,
                                           p.z_near, p.z_far);
  GBuffer g = makeGBuffer(p.width, p.height, cam, p.irradiance_scale);
  SurfaceSample m = p.material;
  if (!p.keep_material_normal) m.normal = encodeNormal(p.plane_normal);
  fillGBuffer(&g, [&](int, int, const Ray& ray) {
    const std::optional<glm::dvec3> hit = intersectPlane(ray, p.plane_point, p.plane_normal);
    SurfaceSample s = m;
    if (!hit || glm::length(*hit - ray.origin) >= p.z_far) {
      s.sky = true;
    } else {
      s.position = *hit;
    }
    return s;
  });
  return g;
}

glm::dvec3 cameraPosition(const Camera& camera) {
  const glm::dvec4 e = glm::inverse(camera.world_to_camera) * glm::dvec4(0.0, 0.0, 0.0, 1.0);
  return glm::dvec3(e) / e.w;
}

glm::dvec3 pixelPositionRelative(const GBuffer& g, int x, int y) {
  CameraRelative cam;
  std::string err;
  if (!makeCameraRelative(g.camera, &cam, &err)) return glm::dvec3(NAN);
  return reconstructPosition(cam, x, y, g.width, g.height, g.z[g.index(x, y)] >> 8);
}

glm::dvec3 pixelPositionWorld(const GBuffer& g, int x, int y) {
  CameraRelative cam;
  std::string err;
  if (!makeCameraRelative(g.camera, &cam, &err)) return glm::dvec3(NAN);
  return reconstructPosition(cam, x, y, g.width, g.height, g.z[g.index(x, y)] >> 8) + cam.position;
}

LightList single(const Light& light) {
  LightList list;
  list.lights.push_back(light);
  return list;
}

}  // namespace tileshade::test
