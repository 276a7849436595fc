// cli/error_report_hard_cases.cpp — the synthetic SHADING_REFERENCE §5 scenes of `tileshade error-report` (grazing light, maximal specular, lights on the surface, degenerate lights).
#include <algorithm>
#include <cmath>
#include <functional>

#include "cli/error_report.h"
#include "scene/camera.h"
#include "scene/light_builders.h"

namespace tileshade::cli {

namespace {

// One pixel of a synthetic G-buffer (docs/shading.md, SPEC 3.1 byte layout).
struct Surface {
  bool sky = true;
  glm::dvec3 position{0.0}, normal{0.0, 0.0, 1.0};
  uint8_t smoothness = 0, specular = 0, material = 0, param = 0;
  uint8_t albedo[3] = {200, 200, 200}, irradiance[3] = {20, 20, 20};
};

struct Ray {
  glm::dvec3 origin, dir;
};

// Deterministic numbers in [0, 1) (splitmix64), the same on every library and machine.
class Numbers {
 public:
  explicit Numbers(uint64_t seed) : state_(seed) {}
  double next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  double in(double lo, double hi) { return lo + (hi - lo) * next(); }

 private:
  uint64_t state_;
};

uint8_t normalByte(double c) { return uint8_t(std::lround((std::clamp(c, -1.0, 1.0) * 0.5 + 0.5) * 255.0)); }

uint32_t bytes(uint8_t b0, uint8_t b1, uint8_t b2, uint8_t b3) {
  return uint32_t(b0) | uint32_t(b1) << 8 | uint32_t(b2) << 16 | uint32_t(b3) << 24;
}

// A width x height G-buffer seen by `camera`, every pixel from fn(x, y, its ray).
GBuffer syntheticGBuffer(int width, int height, const Camera& camera,
                         const std::function<Surface(int, int, const Ray&)>& fn) {
  GBuffer g;
  g.resize(width, height);
  g.camera = camera;
  const glm::dmat4 inv = glm::inverse(camera.world_to_ndc);
  const glm::dvec4 e = glm::inverse(camera.world_to_camera) * glm::dvec4(0.0, 0.0, 0.0, 1.0);
  const glm::dvec3 eye = glm::dvec3(e) / e.w;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double nx = 2.0 * (x + 0.5) / width - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / height;
      const glm::dvec4 a = inv * glm::dvec4(nx, ny, 0.0, 1.0), b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
      const Ray ray{eye, glm::normalize(glm::dvec3(b) / b.w - glm::dvec3(a) / a.w)};
      const Surface s = fn(x, y, ray);
      const size_t i = g.index(x, y);
      if (s.sky) {
        g.setSkyPixel(i);
        continue;
      }
      const glm::dvec3 n = glm::normalize(s.normal);
      g.gb0[i] = bytes(normalByte(n.x), normalByte(n.y), normalByte(n.z), s.smoothness);
      g.gb1[i] = bytes(s.albedo[0], s.albedo[1], s.albedo[2], s.specular);
      g.gb2[i] = bytes(255, 0, s.param, s.material);
      g.gb3[i] = bytes(s.irradiance[0], s.irradiance[1], s.irradiance[2], 0);
      g.z[i] = encodeDepth24(camera.world_to_ndc, s.position) << 8;
    }
  return g;
}

// The hit of a ray with the plane through p0 with normal n, at most `far` away.
bool hitPlane(const Ray& ray, const glm::dvec3& p0, const glm::dvec3& n, double far, glm::dvec3* hit) {
  const double den = glm::dot(ray.dir, n);
  if (!(std::fabs(den) > 1e-12)) return false;
  const double t = glm::dot(p0 - ray.origin, n) / den;
  if (!(t > 0.0 && t < far)) return false;
  *hit = ray.origin + t * ray.dir;
  return true;
}

glm::dvec3 warmOrCold(Numbers& r) { return {r.in(0.4, 1.0), r.in(0.4, 1.0), r.in(0.4, 1.0)}; }

// §5.2 and §5.16: a floor and a wall seen at a grazing angle, every light hovering within a few
// percent of its radius above or below one of them, so N . L is tiny (positive or negative) almost
// everywhere and the normal cones sit at the edge of their test. Standard, metallic, skin (wrap)
// and emissive bands; bumped normals widen the cones.
Scene grazingScene(int w, int h) {
  const Camera cam = makePerspectiveCamera({0.0, 0.9, 6.0}, {0.0, 0.2, -12.0}, {0.0, 1.0, 0.0}, 55.0,
                                           double(w) / h, 0.1, 80.0);
  Scene s;
  s.gbuffer = syntheticGBuffer(w, h, cam, [](int, int, const Ray& ray) {
    Surface f;
    glm::dvec3 floor_hit, wall_hit;
    const bool on_floor = hitPlane(ray, {0, 0, 0}, {0, 1, 0}, 70.0, &floor_hit);
    const bool on_wall = hitPlane(ray, {-4, 0, 0}, {1, 0, 0}, 70.0, &wall_hit);
    if (on_wall && (!on_floor || glm::length(wall_hit - ray.origin) < glm::length(floor_hit - ray.origin))) {
      f.sky = false;
      f.position = wall_hit;
      f.normal = {1.0, 0.03 * std::sin(3.1 * wall_hit.y), 0.03 * std::cos(2.3 * wall_hit.z)};
    } else if (on_floor) {
      f.sky = false;
      f.position = floor_hit;
      f.normal = {0.04 * std::sin(2.7 * floor_hit.x), 1.0, 0.04 * std::cos(1.9 * floor_hit.z)};
    } else {
      return f;
    }
    const int band = int(std::floor(f.position.z * 0.5 + f.position.x * 0.25)) & 3;
    f.material = uint8_t(band == 0 ? 0 : band == 1 ? 1 : band == 2 ? 5 : (f.position.x > 0 ? 2 : 0));
    f.param = 160;
    f.smoothness = uint8_t(90 + 40 * band);
    f.specular = 60;
    f.irradiance[0] = f.irradiance[1] = f.irradiance[2] = 6;
    return f;
  });
  Numbers r(0x67a2);
  for (int i = 0; i < 160; ++i) {
    const double R = r.in(1.5, 5.0), lift = r.in(-0.04, 0.04) * R;
    const int kind = i % 3;
    const bool wall = i % 5 == 0;
    const glm::dvec3 p = wall ? glm::dvec3(-4.0 + lift, r.in(0.2, 3.0), r.in(-30.0, 3.0))
                              : glm::dvec3(r.in(-4.0, 6.0), lift, r.in(-30.0, 3.0));
    const glm::dvec3 along = wall ? glm::dvec3(0, 0, 1) : glm::dvec3(std::cos(i * 1.3), 0, std::sin(i * 1.3));
    const glm::dvec3 color = warmOrCold(r);
    if (kind == 0) s.lights.lights.push_back(makePointLight(p, color, r.in(2.0, 8.0), R));
    else if (kind == 1)
      s.lights.lights.push_back(makeSpotLight(p, along + glm::dvec3(0, wall ? 0 : -0.02, 0), 20, 50, color, r.in(4, 12), R));
    else s.lights.lights.push_back(makeLineLight(p - along * 0.8, p + along * 0.8, color, r.in(2.0, 6.0), R));
  }
  return s;
}

// §5.4, §5.5 and §5.19: n = 2048 (smoothness 255) everywhere, full specular albedo, bumped 8-bit
// normals (N . H slightly above 1 after decoding), and a light at the mirror direction of the view
// over a grid of surface points: the exact lobe's peak, where the kernel's pow, rsqrt and the SG
// lobe are least accurate. A few lights are bright enough to clamp at 65504.
Scene maxSpecularScene(int w, int h) {
  const Camera cam = makePerspectiveCamera({0.0, 0.0, 5.0}, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 60.0,
                                           double(w) / h, 0.1, 60.0);
  auto normalAt = [](const glm::dvec3& p) {
    return glm::dvec3(0.12 * std::sin(1.7 * p.x + 0.4 * p.y), 0.12 * std::cos(1.3 * p.y), 1.0);
  };
  Scene s;
  s.gbuffer = syntheticGBuffer(w, h, cam, [&](int, int, const Ray& ray) {
    Surface f;
    if (!hitPlane(ray, {0, 0, 0}, {0, 0, 1}, 50.0, &f.position)) return f;
    f.sky = false;
    f.normal = normalAt(f.position);
    f.smoothness = 255;
    f.specular = 255;
    f.material = uint8_t(f.position.x < 0 ? 1 : 0);  // metallic left, standard right
    f.albedo[0] = 250, f.albedo[1] = 220, f.albedo[2] = 180;
    f.irradiance[0] = f.irradiance[1] = f.irradiance[2] = 4;
    return f;
  });
  const glm::dvec3 eye(0.0, 0.0, 5.0);
  Numbers r(0x5bec);
  for (int gy = 0; gy < 8; ++gy)
    for (int gx = 0; gx < 12; ++gx) {
      const glm::dvec3 P(-3.6 + 0.65 * gx + r.in(-0.1, 0.1), -2.0 + 0.55 * gy + r.in(-0.1, 0.1), 0.0);
      const glm::dvec3 N = glm::normalize(normalAt(P)), V = glm::normalize(eye - P);
      const glm::dvec3 R = 2.0 * glm::dot(N, V) * N - V;
      const double dist = r.in(0.6, 2.0);
      const bool bright = (gx + gy) % 17 == 0;
      const glm::dvec3 color = warmOrCold(r);
      if ((gx + gy) % 3 == 2)
        s.lights.lights.push_back(makeLineLight(P + R * dist - glm::dvec3(0.3, 0, 0), P + R * dist + glm::dvec3(0.3, 0, 0),
                                            color, bright ? 2e3 : r.in(1.0, 10.0), 2.5 * dist));
      else s.lights.lights.push_back(makePointLight(P + R * dist, color, bright ? 2e3 : r.in(1.0, 10.0), 2.5 * dist));
    }
  return s;
}

// §5.1, §5.3 and §5.15: lights on the surface (8 at a pixel's reconstructed point, d^2 = 0 in the
// reference: a spike the kernel's float P cannot place, inside its rounding bound; 40 within a
// millimetre above it), lights behind translucent and
// foliage surfaces on the view ray (L = -V), the camera inside lights and lights across the near
// plane, over a wall of every material.
Scene lightsOnSurfaceScene(int w, int h) {
  const glm::dvec3 eye(0.0, 0.0, 4.0);
  const Camera cam = makePerspectiveCamera(eye, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 70.0, double(w) / h, 0.1, 40.0);
  Scene s;
  s.gbuffer = syntheticGBuffer(w, h, cam, [](int, int, const Ray& ray) {
    Surface f;
    if (!hitPlane(ray, {0, 0, 0}, {0, 0, 1}, 30.0, &f.position)) return f;
    f.sky = false;
    f.normal = {0.05 * std::sin(2.0 * f.position.y), 0.0, 1.0};
    const int column = std::clamp(int(std::floor((f.position.x + 3.0) / 1.0)), 0, 5);
    f.material = uint8_t(column);  // standard, metallic, skin, translucent, foliage, emissive
    f.param = 200;
    f.smoothness = 170;
    f.specular = 90;
    return f;
  });
  Numbers r(0x1a5e);
  for (int i = 0; i < 48; ++i) {  // on the surface, at a pixel's reconstructed point or just above
    const int x = int(r.in(0, w)), y = int(r.in(0, h));
    CameraRelative rel;
    std::string ignored;
    if (!makeCameraRelative(s.gbuffer.camera, &rel, &ignored)) break;
    const uint32_t d = s.gbuffer.z[s.gbuffer.index(x, y)] >> 8;
    if (d >= (kSkyThreshold >> 8)) continue;
    const glm::dvec3 P = reconstructPosition(rel, x, y, w, h, d) + rel.position;
    const double lift = i < 8 ? 0.0 : r.in(1e-4, 1e-3);
    s.lights.lights.push_back(makePointLight(P + glm::dvec3(0, 0, lift), warmOrCold(r), r.in(0.2, 1.0), r.in(0.5, 1.5)));
  }
  for (int i = 0; i < 24; ++i) {  // behind the wall, on the view ray through a point of it: L = -V
    const glm::dvec3 P(r.in(-3.0, 3.0), r.in(-2.0, 2.0), 0.0);
    const glm::dvec3 behind = P + glm::normalize(P - eye) * r.in(0.3, 1.5);
    s.lights.lights.push_back(makePointLight(behind, warmOrCold(r), r.in(1.0, 4.0), r.in(1.5, 3.0)));
  }
  s.lights.lights.push_back(makePointLight(eye, {1, 1, 1}, 2.0, 8.0));                             // at the eye
  s.lights.lights.push_back(makePointLight(eye + glm::dvec3(0, 0, -0.05), {1, 0.8, 0.6}, 2.0, 6.0));  // on the near plane
  s.lights.lights.push_back(makeSpotLight(eye + glm::dvec3(0, 0, 0.2), {0, 0, -1}, 10, 30, {1, 1, 1}, 8.0, 9.0));
  s.lights.lights.push_back(makeLineLight(eye + glm::dvec3(-2, 0, 0.5), eye + glm::dvec3(2, 0, -0.5), {0.6, 0.8, 1}, 2.0, 6.0));
  return s;
}

// §5.13, §5.14 and §5.17: degenerate spot cones (inner = outer, inner > outer, outer 0, outer
// 90..180, a 1-degree falloff), zero-length and tiny line lights, and large spheres centred on
// tile corners, over a bumped plane.
Scene degenerateLightsScene(int w, int h) {
  const glm::dvec3 eye(0.0, 0.0, 5.0);
  const Camera cam = makePerspectiveCamera(eye, {0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 60.0, double(w) / h, 0.1, 60.0);
  Scene s;
  s.gbuffer = syntheticGBuffer(w, h, cam, [](int, int, const Ray& ray) {
    Surface f;
    if (!hitPlane(ray, {0, 0, 0}, {0, 0, 1}, 50.0, &f.position)) return f;
    f.sky = false;
    f.normal = {0.08 * std::sin(3.0 * f.position.x), 0.08 * std::cos(2.5 * f.position.y), 1.0};
    f.material = uint8_t((int(std::floor(f.position.x * 0.7)) & 1) ? 1 : 0);
    f.smoothness = 150;
    f.specular = 90;
    f.albedo[0] = 180, f.albedo[1] = 150, f.albedo[2] = 120;
    f.irradiance[0] = f.irradiance[1] = f.irradiance[2] = 10;
    return f;
  });
  const double cones[][2] = {{20, 20}, {40, 20}, {0, 0}, {10, 0}, {89.9, 90}, {30, 90},
                             {90, 120}, {170, 180}, {180, 180}, {0, 180}, {1, 1.5}};
  Numbers r(0xde9e);
  int k = 0;
  for (const auto& c : cones)
    for (int rep = 0; rep < 3; ++rep, ++k) {
      const glm::dvec3 p(-3.5 + 0.23 * k, r.in(-1.8, 1.8), r.in(0.4, 1.6));
      const glm::dvec3 dir(r.in(-0.4, 0.4), r.in(-0.4, 0.4), -1.0);
      s.lights.lights.push_back(makeSpotLight(p, dir, c[0], c[1], warmOrCold(r), r.in(3.0, 8.0), r.in(2.0, 5.0)));
    }
  for (int i = 0; i < 24; ++i) {  // zero-length, below the guard, and a few millimetres long
    const glm::dvec3 a(r.in(-3.5, 3.5), r.in(-2.0, 2.0), r.in(0.2, 1.2));
    const double len = i % 3 == 0 ? 0.0 : i % 3 == 1 ? 1e-7 : 3e-3;
    s.lights.lights.push_back(makeLineLight(a, a + glm::dvec3(len, 0, 0), warmOrCold(r), r.in(1.0, 4.0), r.in(1.5, 4.0)));
  }
  CameraRelative rel;
  std::string ignored;
  if (makeCameraRelative(cam, &rel, &ignored))
    for (int ty = 1; ty * 64 < h; ++ty)  // big spheres on tile corners, and ones that only graze them
      for (int tx = 1; tx * 64 < w; ++tx) {
        const int x = tx * 64, y = ty * 64;
        const uint32_t d = s.gbuffer.z[s.gbuffer.index(x, y)] >> 8;
        if (d >= (kSkyThreshold >> 8)) continue;
        const glm::dvec3 P = reconstructPosition(rel, x, y, w, h, d) + rel.position;
        const glm::dvec3 toward = glm::normalize(eye - P);
        s.lights.lights.push_back(makePointLight(P + 0.02 * toward, {1, 0.9, 0.8}, 1.0, 1.5));
        s.lights.lights.push_back(makePointLight(P + 0.999 * toward, {0.3, 0.6, 1}, 4.0, 1.0));
      }
  return s;
}

}  // namespace

void errorReportSyntheticHardCases(int width, int height, std::vector<NamedScene>* out) {
  out->push_back({"grazing", "hard case (§5.2, §5.16): floor and wall lit at grazing N.L by 160 lights hovering on them",
                  grazingScene(width, height)});
  out->push_back({"max_specular",
                  "hard case (§5.4, §5.5, §5.19): n = 2048 with 96 lights at the mirror direction, some clamping",
                  maxSpecularScene(width, height)});
  out->push_back({"lights_on_surface",
                  "hard case (§5.1, §5.3, §5.15): lights on the surface, behind it on the view ray, at the eye",
                  lightsOnSurfaceScene(width, height)});
  out->push_back({"degenerate_lights",
                  "hard case (§5.13, §5.14, §5.17): degenerate spot cones, zero-length lines, spheres on tile corners",
                  degenerateLightsScene(width, height)});
}

}  // namespace tileshade::cli
