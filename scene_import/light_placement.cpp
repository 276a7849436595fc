// scene_import/light_placement.cpp — area-weighted surface sampling with a splitmix64 stream.
#include "scene_import/light_placement.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tileshade::import {

namespace {

struct Rng {  // splitmix64: the same numbers on every platform (no std:: distributions)
  uint64_t state;
  explicit Rng(uint64_t seed) : state(seed ^ 0x243F6A8885A308D3ull) {}
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double range(double a, double b) { return a + (b - a) * uniform(); }
};

glm::dvec3 anyTangent(const glm::dvec3& n) {
  const glm::dvec3 a = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(n, a));
}

}  // namespace

LightList placeLights(const Model& model, int count, uint64_t seed) {
  LightList out;
  if (count <= 0 || model.triangles.empty()) return out;
  std::vector<double> cdf(model.triangles.size());
  double total = 0;
  for (size_t i = 0; i < model.triangles.size(); ++i) {
    const Triangle& t = model.triangles[i];
    total += 0.5 * glm::length(glm::cross(glm::dvec3(t.p[1] - t.p[0]), glm::dvec3(t.p[2] - t.p[0])));
    cdf[i] = total;
  }
  const double diag = glm::length(model.bounds_hi - model.bounds_lo);
  Rng rng(seed);
  for (int i = 0; i < count; ++i) {
    const double pick = rng.uniform() * total;
    const size_t ti = std::min(size_t(std::upper_bound(cdf.begin(), cdf.end(), pick) - cdf.begin()), cdf.size() - 1);
    const Triangle& t = model.triangles[ti];
    double b1 = rng.uniform(), b2 = rng.uniform();
    if (b1 + b2 > 1) {
      b1 = 1 - b1;
      b2 = 1 - b2;
    }
    const glm::dvec3 p0(t.p[0]), p1(t.p[1]), p2(t.p[2]);
    const glm::dvec3 p = p0 + b1 * (p1 - p0) + b2 * (p2 - p0);
    glm::dvec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    const glm::dvec3 vn = glm::dvec3(t.n[0]) + glm::dvec3(t.n[1]) + glm::dvec3(t.n[2]);
    if (glm::dot(vn, n) < 0) n = -n;  // face the side the model's normals face
    const glm::dvec3 tangent = anyTangent(n);
    Light l;
    l.radius = diag * rng.range(0.05, 0.15);
    l.intensity = std::pow(0.25 * l.radius, 2.0) * rng.range(1.0, 3.0);
    const double hue = rng.uniform();
    const glm::dvec3 warm(1.0, 0.72, 0.42), cool(0.62, 0.76, 1.0), white(1.0, 0.96, 0.9);
    l.color = hue < 0.45 ? warm : (hue < 0.75 ? white : cool);
    l.color *= rng.range(0.85, 1.0);
    const double kind = rng.uniform();
    if (kind < 0.6) {
      l.type = LightType::Point;
      l.position = p + n * diag * rng.range(0.005, 0.03);
    } else if (kind < 0.85) {
      l.type = LightType::Spot;
      l.position = p + n * diag * rng.range(0.03, 0.08);
      l.direction = glm::normalize(-n + tangent * rng.range(-0.5, 0.5));
      l.inner_angle_deg = rng.range(15.0, 30.0);
      l.outer_angle_deg = l.inner_angle_deg + rng.range(5.0, 15.0);
    } else {
      l.type = LightType::Line;
      const double half = diag * rng.range(0.01, 0.04);
      const glm::dvec3 c = p + n * diag * rng.range(0.005, 0.02);
      l.position = c - tangent * half;
      l.end = c + tangent * half;
    }
    l.diffuse_only = rng.uniform() < 0.2;
    if (rng.uniform() < 0.15) {
      l.num_clip_planes = 1;
      // Lit in front of the surface only. The plane sits 0.2% of the diagonal behind the surface,
      // not through it: a plane through the lit surface itself would make every pixel of it a
      // knife-edge case whose side float and double may round differently.
      l.clip_planes[0] = glm::dvec4(n, -glm::dot(n, p) + 0.002 * diag);
    }
    out.lights.push_back(l);
  }
  return out;
}

}  // namespace tileshade::import
