// tests/test_reference_lights.cpp — reference spot cones, line lights and culling-invariance.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "reference/reference_brdf.h"
#include "reference/reference_lights.h"
#include "reference/reference_shader.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::test;

namespace {

constexpr double kDeg = M_PI / 180.0;

double relDiff(const glm::dvec3& got, const glm::dvec3& want) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    worst = std::fmax(worst, std::fabs(got[i] - want[i]) / std::fmax(std::fabs(want[i]), 1e-300));
  return worst;
}

// Rodrigues: v rotated by angle about the unit axis k (k perpendicular to v).
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double angle) {
  return v * std::cos(angle) + glm::cross(k, v) * std::sin(angle);
}

struct SpotSetup {
  GBuffer g;
  int x = 14, y = 10;
  glm::dvec3 O, u, k;  // light position, unit light->surface direction, rotation axis
};

SpotSetup spotSetup() {
  PlaneSceneParams p;
  p.material.albedo = {180, 160, 140};
  p.material.specular_albedo = 120;
  p.material.smoothness = 140;
  SpotSetup s{makePlaneGBuffer(p)};
  const glm::dvec3 P = pixelPositionWorld(s.g, s.x, s.y);
  const glm::dvec3 to_light = glm::normalize(glm::dvec3(0.3, -0.2, 1.0));
  s.O = P + 2.0 * to_light;
  s.u = -to_light;
  s.k = glm::normalize(glm::cross(s.u, glm::dvec3(1.0, 0.0, 0.0)));
  return s;
}

// The spot (axis at `angle_deg` from the light->pixel direction) over the same point light.
glm::dvec3 spotAt(const SpotSetup& s, double angle_deg, double inner, double outer) {
  const Light spot = makeSpotLight(s.O, rotate(s.u, s.k, angle_deg * kDeg), inner, outer, {1.0, 0.9, 0.8}, 4.0, 5.0);
  return shadeReferencePixel(s.g, single(spot), s.x, s.y, {}).rgb;
}
glm::dvec3 pointAt(const SpotSetup& s) {
  return shadeReferencePixel(s.g, single(makePointLight(s.O, {1.0, 0.9, 0.8}, 4.0, 5.0)), s.x, s.y, {}).rgb;
}

// Frostbite/glTF spot shape written from the formula: saturate((cos a - cos o) / max(1e-3, cos i - cos o))^2.
double shape(double angle_deg, double inner, double outer) {
  const double ci = std::cos(std::fmin(inner, outer) * kDeg), co = std::cos(outer * kDeg);
  const double t = std::fmin(1.0, std::fmax(0.0, (std::cos(angle_deg * kDeg) - co) / std::fmax(1e-3, ci - co)));
  return t * t;
}

bool allFinite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

TEST_CASE("reference spot cone is zero outside, full inside and smooth between", "[reference]") {
  const SpotSetup s = spotSetup();
  const glm::dvec3 point = pointAt(s);
  REQUIRE(point.x > 0.0);
  CHECK(spotAt(s, 31.0, 20.0, 30.0) == glm::dvec3(0.0));  // just outside the outer cone
  CHECK(spotAt(s, 19.0, 20.0, 30.0) == point);            // inside the inner cone: shape is 1
  for (const double a : {21.0, 25.0, 29.0}) {
    const double want = shape(a, 20.0, 30.0);
    REQUIRE(want > 0.0);
    REQUIRE(want < 1.0);
    CHECK(relDiff(spotAt(s, a, 20.0, 30.0), point * want) < 1e-9);
  }
}

TEST_CASE("reference spot with inner == outer is a finite step", "[reference]") {
  const SpotSetup s = spotSetup();
  const glm::dvec3 point = pointAt(s);
  CHECK(spotAt(s, 29.0, 30.0, 30.0) == point);
  CHECK(spotAt(s, 31.0, 30.0, 30.0) == glm::dvec3(0.0));
  // Within the 1e-3 cosine guard band the ramp is (cos a - cos 30) / 1e-3.
  const glm::dvec3 edge = spotAt(s, 29.97, 30.0, 30.0);
  CHECK(allFinite(edge));
  CHECK(relDiff(edge, point * shape(29.97, 30.0, 30.0)) < 1e-6);
  CHECK(spotAt(s, 30.0, 30.0, 30.0).x <= point.x * 1e-6);
}

TEST_CASE("reference spot with inner > outer behaves as inner = outer", "[reference]") {
  const SpotSetup s = spotSetup();
  for (const double a : {10.0, 29.0, 29.97, 30.0, 31.0}) CHECK(spotAt(s, a, 40.0, 30.0) == spotAt(s, a, 30.0, 30.0));
}

TEST_CASE("reference line light equals a point light at the closest point of the segment", "[reference]") {
  PlaneSceneParams p;
  p.material.albedo = {200, 190, 180};
  p.material.specular_albedo = 60;
  p.material.smoothness = 100;
  const GBuffer g = makePlaneGBuffer(p);
  const glm::dvec3 A(-1.5, 0.5, 0.8), B(1.2, -0.3, 1.1);
  const glm::dvec3 color(1.0, 0.8, 0.6);
  const double intensity = 3.0, R = 4.0;
  const LightList line = single(makeLineLight(A, B, color, intensity, R));
  auto pointShade = [&](const glm::dvec3& q, int x, int y) {
    return shadeReferencePixel(g, single(makePointLight(q, color, intensity, R)), x, y, {}).rgb;
  };
  const int samples = 100000;
  const double h = 1.0 / samples;  // parameter spacing of the brute-force search
  int checked = 0;
  for (const auto& px : {std::pair{2, 2}, std::pair{16, 12}, std::pair{30, 20}, std::pair{5, 18}, std::pair{25, 4}}) {
    const glm::dvec3 P = pixelPositionWorld(g, px.first, px.second);
    double best = INFINITY, best_t = 0;
    for (int i = 0; i <= samples; ++i) {
      const double t = double(i) / samples;
      const glm::dvec3 q = A + t * (B - A);
      const double d2 = glm::dot(q - P, q - P);
      if (d2 < best) best = d2, best_t = t;
    }
    const glm::dvec3 want = pointShade(A + best_t * (B - A), px.first, px.second);
    // The sampled point is within h/2 of the true closest point: bound the change of the point
    // light's contribution over that distance by finite differences (x2 for curvature).
    const glm::dvec3 lo = pointShade(A + std::fmax(0.0, best_t - h / 2) * (B - A), px.first, px.second);
    const glm::dvec3 hi = pointShade(A + std::fmin(1.0, best_t + h / 2) * (B - A), px.first, px.second);
    const glm::dvec3 got = shadeReferencePixel(g, line, px.first, px.second, {}).rgb;
    for (int c = 0; c < 3; ++c) {
      const double tol = 2.0 * std::fmax(std::fabs(lo[c] - want[c]), std::fabs(hi[c] - want[c])) + 1e-12 * want[c];
      INFO("pixel " << px.first << "," << px.second << " t = " << best_t << " channel " << c);
      CHECK(std::fabs(got[c] - want[c]) <= tol);
    }
    if (want.x > 0.0) ++checked;
  }
  CHECK(checked >= 4);
}

TEST_CASE("reference zero-length line light equals a point light at its start", "[reference]") {
  PlaneSceneParams p;
  p.material.specular_albedo = 200;
  p.material.smoothness = 180;
  const GBuffer g = makePlaneGBuffer(p);
  const glm::dvec3 A(0.4, 0.2, 1.0);
  const LightList line = single(makeLineLight(A, A, {1.0, 1.0, 1.0}, 2.0, 3.0));
  const LightList point = single(makePointLight(A, {1.0, 1.0, 1.0}, 2.0, 3.0));
  for (int y = 0; y < g.height; y += 4)
    for (int x = 0; x < g.width; x += 4) {
      const glm::dvec3 a = shadeReferencePixel(g, line, x, y, {}).rgb;
      REQUIRE(allFinite(a));
      REQUIRE(a == shadeReferencePixel(g, point, x, y, {}).rgb);
    }
}

TEST_CASE("reference block culling never changes a pixel", "[reference]") {
  // Brute force: every light at every pixel (shadeReferencePixel) against the block-culled render.
  const Camera cam = makePerspectiveCamera({0.5, 3.0, 7.0}, {0, 0, 0}, {0, 1, 0}, 60.0, 1.5, 0.1, 60.0);
  GBuffer g = makeGBuffer(150, 100, cam);
  fillGBuffer(&g, [](int x, int y, const Ray& ray) {
    SurfaceSample s;
    // A floor and a tilted back wall; a few sky pixels where neither is hit.
    const auto floor = intersectPlane(ray, {0, 0, 0}, {0, 1, 0});
    const auto wall = intersectPlane(ray, {0, 0, -3}, glm::normalize(glm::dvec3(0.3, 0.0, 1.0)));
    const bool use_wall = wall && (!floor || glm::length(*wall - ray.origin) < glm::length(*floor - ray.origin));
    if (!floor && !wall) return SurfaceSample{true};
    s.position = use_wall ? *wall : *floor;
    s.normal = encodeNormal(use_wall ? glm::dvec3(0.3, 0.0, 1.0) : glm::dvec3(0, 1, 0));
    s.material_id = uint8_t((x / 7 + y / 5) % 6);
    s.material_param = uint8_t(x * 5);
    s.specular_albedo = uint8_t(y * 7);
    s.smoothness = uint8_t(x * 3 + y);
    s.stencil = uint8_t(1u << (x % 4));
    if (glm::length(s.position - ray.origin) > 40.0) s.sky = true;
    return s;
  });
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-4.0, 4.0), r(0.3, 3.0);
  LightList lights;
  for (int k = 0; k < 60; ++k) {
    const glm::dvec3 a(u(rng), u(rng) * 0.3 + 1.0, u(rng) - 1.0);
    Light l = k % 3 == 0 ? makePointLight(a, {1, 1, 1}, 2.0, r(rng))
            : k % 3 == 1 ? makeSpotLight(a, glm::dvec3(u(rng), -3.0, u(rng)), 10.0 + k, 20.0 + 2 * k, {1, .5, .2}, 3.0, 2 * r(rng))
                         : makeLineLight(a, a + glm::dvec3(u(rng), 0.0, u(rng)) * 0.5, {.2, .6, 1}, 2.0, r(rng));
    l.stencil_mask = uint8_t(k % 5 == 0 ? 0x3 : 0);
    l.diffuse_only = k % 4 == 0;
    if (k % 7 == 0) {
      l.num_clip_planes = 1;
      l.clip_planes[0] = glm::dvec4(1.0, 0.0, 0.0, -a.x);
    }
    lights.lights.push_back(l);
  }
  // Spots whose range just exceeds their height over the floor: the lit disc reaches the rim of
  // the spherical sector, where its bounding sphere is tight (both cases of SHADING_REFERENCE §3.4).
  lights.lights.push_back(makeSpotLight({0.0, 2.0, 0.0}, {0, -1, 0}, 10.0, 30.0, {1, 1, 1}, 2.0, 2.2));
  lights.lights.push_back(makeSpotLight({-1.5, 1.5, -0.5}, {0.1, -1, 0}, 20.0, 60.0, {1, 1, 1}, 2.0, 1.75));
  lights.lights.push_back(makeSpotLight({1.5, 0.8, 1.0}, {0, -1, 0}, 20.0, 100.0, {1, 1, 1}, 2.0, 1.0));
  lights.lights.push_back(makeLineLight({-2.0, 0.5, 1.0}, {2.0, 0.5, 0.5}, {1, 1, 1}, 2.0, 0.8));
  for (const SpecularModel model : {SpecularModel::Exact, SpecularModel::SphericalGaussian}) {
    HdrImage img;
    ReferenceStats st;
    std::string err;
    REQUIRE(renderReference(g, lights, {model, 2}, &img, &st, &err));
    CHECK(st.lit_light_pixels > 0);
    int differing = 0;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const ReferencePixel px = shadeReferencePixel(g, lights, x, y, {model, 1});
        const uint16_t* o = &img.rgba[4 * g.index(x, y)];
        if (!px.lit) {
          differing += o[0] != 0 || o[1] != 0 || o[2] != 0 || o[3] != 0;
          continue;
        }
        differing += o[0] != ref::storeHalfRounded(px.rgb.x) || o[1] != ref::storeHalfRounded(px.rgb.y) ||
                     o[2] != ref::storeHalfRounded(px.rgb.z) || o[3] != 0x3C00;
      }
    CHECK(differing == 0);
  }
}

TEST_CASE("reference light bounds contain every lit point", "[reference]") {
  // Points sampled densely near the edges of each light's support (the sector rim of a spot,
  // the end caps of a line): wherever a light contributes, its culling bound must contain the point.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const glm::dvec3 O(0.3, -0.2, 0.5), D = glm::normalize(glm::dvec3(0.2, -1.0, 0.3));
  const glm::dvec3 k1 = glm::normalize(glm::cross(D, glm::dvec3(1, 0, 0))), k2 = glm::cross(D, k1);
  const double R = 3.0;
  LightList lights;
  for (const double outer : {0.0, 5.0, 30.0, 44.9, 45.0, 45.1, 60.0, 89.0, 90.0, 91.0, 135.0, 180.0})
    lights.lights.push_back(makeSpotLight(O, D, outer * 0.5, outer, {1, 1, 1}, 1.0, R));
  lights.lights.push_back(makePointLight(O, {1, 1, 1}, 1.0, R));
  lights.lights.push_back(makeLineLight(O, O + 2.0 * D, {1, 1, 1}, 1.0, R));
  const std::vector<ref::PreparedLight> prepared = ref::prepareLights(lights, glm::dvec3(0.0));
  REQUIRE(prepared.size() == lights.lights.size());
  int lit = 0;
  for (size_t j = 0; j < prepared.size(); ++j) {
    const double outer = lights.lights[j].type == LightType::Spot ? lights.lights[j].outer_angle_deg : 180.0;
    for (int i = 0; i < 20000; ++i) {
      // Angle up to 1 degree beyond the outer cone, distance biased towards the radius.
      const double a = std::fmin(180.0, outer + 1.0) * kDeg * std::sqrt(u01(rng));
      const double ph = 2.0 * M_PI * u01(rng);
      const glm::dvec3 dir = std::cos(a) * D + std::sin(a) * (std::cos(ph) * k1 + std::sin(ph) * k2);
      const double dist = R * (1.0 - 0.1 * u01(rng) * u01(rng)) + (lights.lights[j].type == LightType::Line ? 2.0 * u01(rng) : 0.0);
      ref::Surface s;
      s.P = O + dist * dir;
      s.N = s.V = -dir;
      glm::dvec3 rgb(0.0);
      if (!ref::addLight(prepared[j], s, SpecularModel::Exact, &rgb)) continue;
      ++lit;
      INFO("light " << j << " angle " << a / kDeg << " dist " << dist);
      REQUIRE(ref::lightMayTouchBox(prepared[j], s.P, s.P));
    }
  }
  CHECK(lit > 50000);
}
