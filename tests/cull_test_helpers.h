// tests/cull_test_helpers.h — shared helpers of the culling tests: views, random regions and lights,
// the exact double attenuation of docs/shading.md, and an adversarial search for a lit sample.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "overlay_runtime/cull_volume.h"
#include "scene/camera.h"
#include "scene/lights.h"
#include "tests/support/synthetic_scene.h"

namespace tileshade::cull_test {

constexpr int kW = 1280, kH = 720;  // 20 x 11.25 tiles: the last tile row is partial
constexpr double kNear = 0.1, kFar = 200.0;

using Rng = std::mt19937_64;
inline double uni(Rng& r, double a, double b) { return std::uniform_real_distribution<double>(a, b)(r); }
inline int uniInt(Rng& r, int a, int b) { return std::uniform_int_distribution<int>(a, b)(r); }
inline double logUni(Rng& r, double a, double b) { return std::exp(uni(r, std::log(a), std::log(b))); }
inline glm::dvec3 unitVec(Rng& r) {
  for (;;) {
    const glm::dvec3 v(uni(r, -1, 1), uni(r, -1, 1), uni(r, -1, 1));
    const double l2 = glm::dot(v, v);
    if (l2 > 1e-4 && l2 <= 1.0) return v / std::sqrt(l2);
  }
}
/// v rotated by `angle` about a random axis perpendicular to it (v unit).
inline glm::dvec3 tilt(Rng& r, const glm::dvec3& v, double angle) {
  glm::dvec3 p = glm::cross(v, unitVec(r));
  while (glm::dot(p, p) < 1e-8) p = glm::cross(v, unitVec(r));
  p = glm::normalize(p);
  return v * std::cos(angle) + p * std::sin(angle);
}

/// A camera, its camera-relative form and an all-sky G-buffer for prepareFrame.
struct View {
  Camera cam;
  CameraRelative rel;
  GBuffer g;
  glm::dvec3 eye, forward;
  double z_near = kNear, z_far = kFar;
};
inline View makeView(bool ortho, glm::dvec3 eye = {3.0, 2.0, 10.0}, glm::dvec3 target = {0.0, 0.5, 0.0},
                     double fov_deg = 60.0, double z_far = kFar) {
  View v;
  v.eye = eye;
  v.z_far = z_far;
  v.forward = glm::normalize(target - eye);
  if (ortho) {
    v.cam.world_to_camera = glm::lookAtRH(eye, target, glm::dvec3(0, 1, 0));
    v.cam.world_to_ndc = glm::orthoRH_ZO(-16.0, 16.0, -9.0, 9.0, kNear, z_far) * v.cam.world_to_camera;
  } else {
    v.cam = makePerspectiveCamera(eye, target, {0, 1, 0}, fov_deg, double(kW) / kH, kNear, z_far);
  }
  std::string err;
  makeCameraRelative(v.cam, &v.rel, &err);
  v.g = test::makeGBuffer(kW, kH, v.cam);
  return v;
}

/// Pixels [x0, x1) x [y0, y1) with depth24 in [zmin, zmax].
struct Rect {
  int x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  uint32_t zmin = 0, zmax = 0;
};
inline uint32_t depthAt(const View& v, double view_dist) {
  return encodeDepth24(v.cam.world_to_ndc, v.eye + v.forward * view_dist);
}
/// Tiles, subtiles, single pixels, border tiles, random rectangles and the whole screen, with
/// random depth extents (including flat slices and the full depth range).
inline Rect randomRect(Rng& r, const View& v) {
  Rect q;
  const int kind = uniInt(r, 0, 5);
  if (kind <= 1) {  // tile or subtile, anywhere (incl. the partial bottom row)
    const int tx = uniInt(r, 0, kW / 64 - 1) * 64, ty = uniInt(r, 0, (kH + 63) / 64 - 1) * 64;
    q = {tx, ty, tx + 64, std::min(ty + 64, kH)};
    if (kind == 1) {
      q.x0 += uniInt(r, 0, 1) * 32;
      q.y0 += uniInt(r, 0, (q.y1 - q.y0 - 1) / 16) * 16;
      q.x1 = q.x0 + 32;
      q.y1 = std::min(q.y0 + 16, kH);
    }
  } else if (kind == 2) {  // one pixel, often on the border
    const int x = uniInt(r, 0, 3) == 0 ? 0 : uniInt(r, 0, 1) ? kW - 1 : uniInt(r, 0, kW - 1);
    const int y = uniInt(r, 0, 3) == 0 ? kH - 1 : uniInt(r, 0, kH - 1);
    q = {x, y, x + 1, y + 1};
  } else if (kind == 3) {  // border tile
    const bool side = uniInt(r, 0, 1);
    const int tx = side ? uniInt(r, 0, 1) * (kW - 64) : uniInt(r, 0, kW / 64 - 1) * 64;
    const int ty = side ? uniInt(r, 0, kH / 64 - 1) * 64 : uniInt(r, 0, 1) * (kH / 64) * 64;
    q = {tx, ty, tx + 64, std::min(ty + 64, kH)};
  } else if (kind == 4) {
    const int x0 = uniInt(r, 0, kW - 1), y0 = uniInt(r, 0, kH - 1);
    q = {x0, y0, uniInt(r, x0 + 1, kW), uniInt(r, y0 + 1, kH)};
  } else {
    q = {0, 0, kW, kH};
  }
  const int dk = uniInt(r, 0, 9);
  double a = logUni(r, v.z_near * 1.01, v.z_far * 0.99), b = logUni(r, v.z_near * 1.01, v.z_far * 0.99);
  if (dk <= 3) b = a * uni(r, 1.0, 1.5);  // a typical tile: a narrow range
  uint32_t za = depthAt(v, a), zb = depthAt(v, std::min(b, v.z_far * 0.99));
  if (dk == 4) zb = za;                             // flat slice
  if (dk == 5) za = 0, zb = kMaxGeometryDepth24;    // everything
  if (dk == 6) za = 0;                              // from the near plane
  q.zmin = std::min(za, zb);
  q.zmax = std::max(za, zb);
  return q;
}
inline RegionBounds bounds(const View& v, const Rect& q) {
  return regionBounds(v.rel, kW, kH, q.x0, q.y0, q.x1, q.y1, q.zmin, q.zmax);
}

/// The 8 exact corners (pixel edges at zmin / zmax) in double, index bits x1, y1, zmax.
inline std::array<glm::dvec3, 8> exactCorners(const View& v, const Rect& q) {
  std::array<glm::dvec3, 8> c;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec4 ndc(2.0 * ((k & 1) ? q.x1 : q.x0) / kW - 1.0, 1.0 - 2.0 * ((k & 2) ? q.y1 : q.y0) / kH,
                         double((k & 4) ? q.zmax : q.zmin) / kDepth24Scale, 1.0);
    const glm::dvec4 h = v.rel.ndc_to_relative * ndc;
    c[size_t(k)] = glm::dvec3(h) / h.w;
  }
  return c;
}
/// A pixel-centre sample of the region: (px, py, depth24) -> camera-relative position in double.
struct Sample {
  int x, y;
  uint32_t d;
};
inline glm::dvec3 position(const View& v, const Sample& s) { return reconstructPosition(v.rel, s.x, s.y, kW, kH, s.d); }
inline Sample randomSample(Rng& r, const Rect& q) {
  Sample s{uniInt(r, q.x0, q.x1 - 1), uniInt(r, q.y0, q.y1 - 1), q.zmin};
  if (q.zmax > q.zmin) {
    // Half uniform in depth24, half uniform in log(depth24 distance from zmax) (the far part).
    const double u = uni(r, 0.0, 1.0);
    const double span = double(q.zmax - q.zmin);
    const double off = uniInt(r, 0, 1) ? u * span : std::exp(u * std::log(span + 1.0)) - 1.0;
    s.d = q.zmax - uint32_t(std::clamp(off, 0.0, span));
  }
  return s;
}

/// A light in exact (double, camera-relative) form, as docs/shading.md sections 3-4 define it.
struct ExactLight {
  LightType type = LightType::Point;
  glm::dvec3 a{0.0}, b{0.0}, dir{0.0, 0.0, -1.0};
  double R = 1.0, threshold = -1.0, cos_o = -1.0, scale = 1.0, offset = 0.0;
};
inline ExactLight exactLight(const Light& l, const glm::dvec3& cam) {
  ExactLight e;
  e.type = l.type;
  e.a = l.position - cam;
  e.b = l.end - cam;
  e.dir = l.direction;
  e.R = l.radius;
  e.threshold = -1.0 / (0.01 + e.R * e.R);
  const double outer = glm::radians(std::clamp(l.outer_angle_deg, 0.0, 180.0));
  const double inner = glm::radians(std::clamp(std::min(l.inner_angle_deg, l.outer_angle_deg), 0.0, 180.0));
  e.cos_o = std::cos(outer);
  e.scale = 1.0 / std::max(0.001, std::cos(inner) - e.cos_o);
  e.offset = -e.cos_o * e.scale;
  return e;
}
/// The light vector Lv from P (line: to the closest point of the segment).
inline glm::dvec3 lightVector(const ExactLight& l, const glm::dvec3& p) {
  if (l.type != LightType::Line) return l.a - p;
  const glm::dvec3 ab = l.b - l.a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 < 1e-12 ? 0.0 : std::clamp(glm::dot(p - l.a, ab) / len2, 0.0, 1.0);
  return l.a + ab * t - p;
}
/// att = max(0, 1/(0.01 + d^2) + threshold) x spot shape (a light at the point counts as lit).
inline double attenuation(const ExactLight& l, const glm::dvec3& p) {
  const glm::dvec3 lv = lightVector(l, p);
  const double d2 = glm::dot(lv, lv);
  const double att = std::max(0.0, 1.0 / (0.01 + d2) + l.threshold);
  if (l.type != LightType::Spot || d2 < 1e-20) return att;
  const double cd = glm::dot(l.dir, -lv / std::sqrt(d2));
  const double s = std::clamp(cd * l.scale + l.offset, 0.0, 1.0);
  return att * s * s;
}
/// A search objective: negative exactly where the light is lit (for hill climbing).
inline double litMeasure(const ExactLight& l, const glm::dvec3& p) {
  const glm::dvec3 lv = lightVector(l, p);
  const double d2 = glm::dot(lv, lv);
  double f = d2 / (l.R * l.R) - 1.0;
  if (l.type == LightType::Spot && d2 > 1e-20) f = std::max(f, l.cos_o - glm::dot(l.dir, -lv / std::sqrt(d2)));
  return f;
}

/// Looks hard for a region sample the light lights: random samples, the samples nearest the
/// light's key points, then coordinate descent on litMeasure from the best start. Returns the
/// number of samples evaluated; *lit set when one has att > 0 (its position in *where).
inline int searchLitSample(const View& v, const Rect& q, const ExactLight& l, Rng& r, int n_random, bool* lit,
                           glm::dvec3* where) {
  const glm::dmat4 to_clip = glm::inverse(v.rel.ndc_to_relative);
  int evals = 0;
  double best_f = 1e300;
  Sample best{q.x0, q.y0, q.zmin};
  *lit = false;
  auto eval = [&](const Sample& s) {
    const glm::dvec3 p = position(v, s);
    ++evals;
    if (attenuation(l, p) > 0.0) {
      *lit = true;
      *where = p;
    }
    const double f = litMeasure(l, p);
    if (f < best_f) best_f = f, best = s;
  };
  for (int i = 0; i < n_random && !*lit; ++i) eval(randomSample(r, q));
  // Targets: the light's position(s), and for spots points along the axis.
  glm::dvec3 targets[5] = {l.a, l.a, l.a, l.a, l.a};
  if (l.type == LightType::Line) targets[1] = l.b, targets[2] = (l.a + l.b) * 0.5;
  if (l.type == LightType::Spot) targets[1] = l.a + l.dir * (0.5 * l.R), targets[2] = l.a + l.dir * l.R;
  for (const glm::dvec3& t : targets) {
    if (*lit) break;
    const glm::dvec4 c = to_clip * glm::dvec4(t, 1.0);
    if (!(c.w > 0.0)) continue;
    const double px = std::floor((c.x / c.w + 1.0) * 0.5 * kW), py = std::floor((1.0 - c.y / c.w) * 0.5 * kH);
    const double dz = std::floor(c.z / c.w * kDepth24Scale);
    const int x = int(std::clamp(px, double(q.x0), double(q.x1 - 1)));
    const int y = int(std::clamp(py, double(q.y0), double(q.y1 - 1)));
    const uint32_t d = uint32_t(std::clamp(dz, double(q.zmin), double(q.zmax)));
    for (const uint32_t dd : {d, q.zmin, q.zmax}) eval({x, y, dd});
  }
  // Coordinate descent with halving steps.
  int sx = std::max(1, (q.x1 - q.x0) / 2), sy = std::max(1, (q.y1 - q.y0) / 2);
  int64_t sd = std::max<int64_t>(1, int64_t(q.zmax - q.zmin) / 2);
  for (int it = 0; it < 300 && !*lit; ++it) {
    const Sample c = best;
    const Sample nb[6] = {{std::max(q.x0, c.x - sx), c.y, c.d}, {std::min(q.x1 - 1, c.x + sx), c.y, c.d},
                          {c.x, std::max(q.y0, c.y - sy), c.d}, {c.x, std::min(q.y1 - 1, c.y + sy), c.d},
                          {c.x, c.y, uint32_t(std::max<int64_t>(q.zmin, int64_t(c.d) - sd))},
                          {c.x, c.y, uint32_t(std::min<int64_t>(q.zmax, int64_t(c.d) + sd))}};
    const double before = best_f;
    for (const Sample& s : nb) eval(s);
    if (best_f < before) continue;
    if (sx == 1 && sy == 1 && sd == 1) break;
    sx = std::max(1, sx / 2), sy = std::max(1, sy / 2), sd = std::max<int64_t>(1, sd / 2);
  }
  return evals;
}

/// A random light near an anchor point (camera-relative): mostly with the anchor close to the
/// boundary of its lit volume; also huge radii, lights behind the camera and around the camera.
inline Light randomLight(Rng& r, const View& v, const glm::dvec3& anchor_rel) {
  const glm::dvec3 anchor = anchor_rel + v.rel.position;
  Light l;
  const int t = uniInt(r, 0, 2);
  l.type = t == 0 ? LightType::Point : t == 1 ? LightType::Spot : LightType::Line;
  const int size = uniInt(r, 0, 19);
  l.radius = size <= 1 ? logUni(r, 100.0, 2000.0) : size == 2 ? logUni(r, 1e-3, 0.02) : logUni(r, 0.02, 50.0);
  const int where = uniInt(r, 0, 9);
  if (where <= 6) {
    l.position = anchor + unitVec(r) * (l.radius * uni(r, 0.7, 1.3));
  } else if (where == 7) {  // behind the camera
    l.position = v.eye - v.forward * uni(r, 0.0, 1.5 * l.radius) + unitVec(r) * uni(r, 0.0, l.radius);
  } else if (where == 8) {  // the camera inside the light
    l.position = v.eye + unitVec(r) * uni(r, 0.0, 0.9 * l.radius);
  } else {
    l.position = v.eye + unitVec(r) * uni(r, 0.0, 100.0);
  }
  if (l.type == LightType::Spot) {
    static const double kOuter[] = {0.0, 45.0, 89.0, 90.0, 120.0, 180.0};
    l.outer_angle_deg = uniInt(r, 0, 2) == 0 ? uni(r, 0.0, 180.0) : kOuter[uniInt(r, 0, 5)];
    l.inner_angle_deg = uniInt(r, 0, 2) == 0 ? l.outer_angle_deg : uni(r, 0.0, l.outer_angle_deg);
    const glm::dvec3 to_anchor = anchor - l.position;
    if (uniInt(r, 0, 1) && glm::dot(to_anchor, to_anchor) > 1e-12) {  // anchor near the cone's edge
      if (uniInt(r, 0, 1)) l.position = anchor - glm::normalize(to_anchor) * (l.radius * uni(r, 0.05, 1.1));
      const double edge = glm::radians(l.outer_angle_deg) * uni(r, 0.9, 1.1) + uni(r, -0.02, 0.02);
      l.direction = tilt(r, glm::normalize(anchor - l.position), std::clamp(edge, 0.0, glm::pi<double>()));
    } else {
      l.direction = unitVec(r);
    }
  } else if (l.type == LightType::Line) {
    const int k = uniInt(r, 0, 4);
    const double len = k == 0 ? 0.0 : logUni(r, 1e-3, 3.0) * l.radius;
    glm::dvec3 dir = unitVec(r);
    if (k >= 3) {  // the segment perpendicular to the anchor's offset: anchor ~R from its middle
      const glm::dvec3 off = l.position - anchor;
      dir = glm::normalize(glm::cross(off, unitVec(r)));
      l.position -= dir * (0.5 * len);
    }
    l.end = l.position + dir * len;
  }
  return l;
}

}  // namespace tileshade::cull_test
