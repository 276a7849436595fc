// tests/test_reference_lambert.cpp — reference diffuse terms and the six materials against hand-evaluated formulas.
#include <cmath>

#include <catch2/catch.hpp>

#include "reference/reference_shader.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::test;

namespace {

double relDiff(const glm::dvec3& got, const glm::dvec3& want) {
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    const double scale = std::fmax(std::fabs(want[i]), 1e-300);
    worst = std::fmax(worst, std::fabs(got[i] - want[i]) / scale);
  }
  return worst;
}

double saturate(double x) { return std::fmin(std::fmax(x, 0.0), 1.0); }

// Point-light attenuation of docs/shading.md §4, written out: max(0, 1/(0.01 + d^2) - 1/(0.01 + R^2)).
double pointAtt(double d2, double R) { return std::fmax(0.0, 1.0 / (0.01 + d2) - 1.0 / (0.01 + R * R)); }

// A unit vector making cos = nl with N (rotated towards a tangent).
glm::dvec3 directionWithCos(const glm::dvec3& N, double nl) {
  const glm::dvec3 t = glm::normalize(glm::cross(N, glm::dvec3(1.0, 0.3, 0.1)));
  return nl * N + std::sqrt(1.0 - nl * nl) * t;
}

// One pixel of a plane scene with the given material and its geometry as a test derives it.
struct MaterialPixel {
  GBuffer g;
  int x = 13, y = 9;
  glm::dvec3 Pw, N, V, A;
};

MaterialPixel materialPixel(uint8_t id, uint8_t param, uint8_t f0 = 0, uint8_t smooth = 0) {
  PlaneSceneParams p;
  p.eye = {0.4, -0.3, 4.0};
  p.plane_normal = glm::normalize(glm::dvec3(0.2, 0.1, 1.0));
  p.material.albedo = {220, 150, 90};
  p.material.material_id = id;
  p.material.material_param = param;
  p.material.specular_albedo = f0;
  p.material.smoothness = smooth;
  MaterialPixel mp{makePlaneGBuffer(p)};
  mp.Pw = pixelPositionWorld(mp.g, mp.x, mp.y);
  mp.N = decodeNormal(encodeNormal(p.plane_normal));
  mp.V = glm::normalize(p.eye - mp.Pw);
  mp.A = decodeAlbedo(p.material.albedo);
  return mp;
}

constexpr double kDist = 1.5, kRadius = 6.0, kIntensity = 2.0;
const glm::dvec3 kColor{1.0, 0.7, 0.4};

glm::dvec3 shadeWithLightAt(const MaterialPixel& mp, const glm::dvec3& L) {
  const LightList lights = single(makePointLight(mp.Pw + kDist * L, kColor, kIntensity, kRadius));
  const ReferencePixel px = shadeReferencePixel(mp.g, lights, mp.x, mp.y, {});
  REQUIRE(px.lit);
  return px.rgb;
}

glm::dvec3 expectedLi() { return kColor * kIntensity * pointAtt(kDist * kDist, kRadius); }

}  // namespace

TEST_CASE("reference Lambert plane under a point light matches the closed form", "[reference]") {
  PlaneSceneParams p;
  p.material.albedo = {200, 128, 60};
  p.material.specular_albedo = 0;
  p.material.irradiance = {0, 0, 0};
  const GBuffer g = makePlaneGBuffer(p);
  const Light light = makePointLight({0.3, -0.4, 1.5}, {1.0, 0.8, 0.5}, 3.0, 4.0);
  const LightList lights = single(light);
  const glm::dvec3 N = decodeNormal(encodeNormal(p.plane_normal));
  const glm::dvec3 A = decodeAlbedo(p.material.albedo);
  const glm::dvec3 C = light.color * light.intensity;
  const double threshold = -1.0 / (0.01 + light.radius * light.radius);
  int lit = 0, dark = 0;
  for (int y = 0; y < g.height; y += 3)
    for (int x = 0; x < g.width; x += 5) {
      const glm::dvec3 P = pixelPositionWorld(g, x, y);
      REQUIRE(std::fabs(P.z) < 1e-5);  // the reconstructed point lies on the analytic plane z = 0
      const glm::dvec3 Lv = light.position - P;
      const double d2 = glm::dot(Lv, Lv);
      const double nl = glm::dot(N, Lv / std::sqrt(d2));
      const glm::dvec3 want = A * std::fmax(0.0, nl) * C * std::fmax(0.0, 1.0 / (0.01 + d2) + threshold);
      const ReferencePixel got = shadeReferencePixel(g, lights, x, y, {});
      REQUIRE(got.lit);
      if (want.x == 0.0) {
        REQUIRE(got.rgb == glm::dvec3(0.0));
        ++dark;
      } else {
        REQUIRE(relDiff(got.rgb, want) < 1e-9);
        ++lit;
      }
    }
  CHECK(lit > 10);
  CHECK(dark > 0);  // the corners are beyond the radius
}

TEST_CASE("reference ambient is albedo times irradiance times irradianceScale", "[reference]") {
  PlaneSceneParams p;
  p.material.albedo = {255, 180, 10};
  p.material.irradiance = {51, 102, 204};
  p.irradiance_scale = 2.5;
  const GBuffer g = makePlaneGBuffer(p);
  const glm::dvec3 want = decodeAlbedo(p.material.albedo) * glm::dvec3(51, 102, 204) / 255.0 * 2.5;
  const ReferencePixel got = shadeReferencePixel(g, LightList{}, 7, 5, {});
  REQUIRE(got.lit);
  CHECK(relDiff(got.rgb, want) < 1e-12);
}

TEST_CASE("reference standard material is Lambert only without specular albedo", "[reference]") {
  const MaterialPixel mp = materialPixel(0, 200);
  const glm::dvec3 L = directionWithCos(mp.N, 0.6);
  CHECK(relDiff(shadeWithLightAt(mp, L), mp.A * 0.6 * expectedLi()) < 1e-9);
  CHECK(shadeWithLightAt(mp, directionWithCos(mp.N, -0.1)) == glm::dvec3(0.0));
}

TEST_CASE("reference skin wrap lights a pixel with N.L slightly negative", "[reference]") {
  const MaterialPixel mp = materialPixel(2, 255);  // m = 1: w = 1
  const double nl = -0.1;
  const double w = 1.0;
  const double q = saturate((nl + w) / (1.0 + w));  // 0.45
  auto smooth = [](double e0, double e1, double v) {
    const double t = saturate((v - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
  };
  const double scatter = smooth(0.0, 0.3, q) * smooth(0.6, 0.3, q);  // 1 * 0.5
  REQUIRE(scatter == Approx(0.5).epsilon(1e-12));
  const glm::dvec3 want = (mp.A * q / (1.0 + w) + glm::dvec3(0.15, 0.03, 0.02) * scatter) * expectedLi();
  const glm::dvec3 got = shadeWithLightAt(mp, directionWithCos(mp.N, nl));
  CHECK(got.x > 0.0);
  CHECK(relDiff(got, want) < 1e-9);
}

TEST_CASE("reference foliage lights the back face by the material parameter", "[reference]") {
  const MaterialPixel mp = materialPixel(4, 102);  // m = 0.4
  const glm::dvec3 got = shadeWithLightAt(mp, directionWithCos(mp.N, -0.5));
  CHECK(relDiff(got, mp.A * (102.0 / 255.0) * 0.5 * expectedLi()) < 1e-9);
  const glm::dvec3 front = shadeWithLightAt(mp, directionWithCos(mp.N, 0.5));
  CHECK(relDiff(front, mp.A * 0.5 * expectedLi()) < 1e-9);
}

TEST_CASE("reference translucent material is lit from behind", "[reference]") {
  const MaterialPixel mp = materialPixel(3, 153);  // m = 0.6
  const double m = 153.0 / 255.0;
  // Light behind the surface, nearly opposite the viewer.
  const glm::dvec3 L = glm::normalize(-mp.V + 0.2 * directionWithCos(mp.N, 0.0));
  REQUIRE(glm::dot(mp.N, L) < 0.0);
  const double y = saturate(glm::dot(mp.V, -(L + mp.N * 0.2)));
  const glm::dvec3 want = mp.A * expectedLi() * (std::pow(y, 4.0) + 0.05) * m;
  const glm::dvec3 got = shadeWithLightAt(mp, L);
  CHECK(got.x > 0.0);
  CHECK(relDiff(got, want) < 1e-9);
}

TEST_CASE("reference emissive adds albedo times parameter times 16 with no lights", "[reference]") {
  const MaterialPixel mp = materialPixel(5, 51);  // m = 0.2
  const ReferencePixel got = shadeReferencePixel(mp.g, LightList{}, mp.x, mp.y, {});
  REQUIRE(got.lit);
  CHECK(relDiff(got.rgb, mp.A * (51.0 / 255.0) * 16.0) < 1e-12);
}

TEST_CASE("reference metallic has no diffuse and an albedo-coloured Fresnel", "[reference]") {
  const uint8_t smooth_byte = 102;  // s = 0.4: n = 2^5 = 32
  const MaterialPixel mp = materialPixel(1, 0, /*f0=*/0, smooth_byte);
  const double n = std::exp2(1.0 + 10.0 * smooth_byte / 255.0);
  const glm::dvec3 L = glm::normalize(2.0 * glm::dot(mp.N, mp.V) * mp.N - mp.V + 0.15 * directionWithCos(mp.N, 0.0));
  const glm::dvec3 H = glm::normalize(L + mp.V);
  const double c = glm::dot(mp.V, H);
  const glm::dvec3 F = mp.A + (glm::dvec3(1.0) - mp.A) * std::pow(1.0 - c, 5.0);
  const double spec = (n + 8.0) / 8.0 * std::pow(glm::dot(mp.N, H), n) * glm::dot(mp.N, L);
  const glm::dvec3 want = F * spec * expectedLi();
  const glm::dvec3 got = shadeWithLightAt(mp, L);
  CHECK(relDiff(got, want) < 1e-9);
  // A diffuse term A * N.L * Li would be well outside that tolerance.
  CHECK(relDiff(want + mp.A * glm::dot(mp.N, L) * expectedLi(), want) > 1e-2);
}

TEST_CASE("reference unknown material id shades like standard", "[reference]") {
  const MaterialPixel standard = materialPixel(0, 77, 40, 180);
  const MaterialPixel unknown = materialPixel(9, 77, 40, 180);
  const glm::dvec3 L = directionWithCos(standard.N, 0.7);
  CHECK(shadeWithLightAt(unknown, L) == shadeWithLightAt(standard, L));
}
