// tests/test_reference_specular.cpp — reference specular: furnace test, SG lobe error, numerical hard cases.
#include <cmath>
#include <cstring>
#include <random>

#include <catch2/catch.hpp>

#include "reference/reference_brdf.h"
#include "reference/reference_shader.h"
#include "scene/hdr_image.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::test;

namespace {

// Directional albedo rho(V) = 1/pi * integral over the L hemisphere of f(L, V) (N.L), with F = 1 and
// f (N.L) taken from the reference's own ref::specularFactor. Integrated over half vectors:
// d omega_L = 4 (V.H) d omega_H, with a midpoint rule in (theta_h, phi_h) that puts most theta nodes
// inside the lobe (|theta_h| < 12 / sqrt(n)) and uses the phi symmetry of V in the xz plane.
double furnace(double n, double theta_v_deg) {
  const glm::dvec3 N(0.0, 0.0, 1.0);
  const double tv = theta_v_deg * M_PI / 180.0;
  const glm::dvec3 V(std::sin(tv), 0.0, std::cos(tv));
  const double split = std::fmin(M_PI / 2, 12.0 / std::sqrt(n));
  const int n_phi = 256;
  double sum = 0.0;
  auto band = [&](double t0, double t1, int steps) {
    const double dt = (t1 - t0) / steps, dphi = M_PI / n_phi;
    for (int i = 0; i < steps; ++i) {
      const double th = t0 + (i + 0.5) * dt;
      for (int j = 0; j < n_phi; ++j) {
        const double ph = (j + 0.5) * dphi;
        const glm::dvec3 H(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        const double vh = glm::dot(V, H);
        if (!(vh > 0.0)) continue;
        const glm::dvec3 L = 2.0 * vh * H - V;
        const double f = ref::specularFactor(N, V, L, glm::dvec3(1.0), n, SpecularModel::Exact).x;
        sum += 2.0 * f * 4.0 * vh * std::sin(th) * dt * dphi;  // x2: phi in [0, pi] only
      }
    }
  };
  band(0.0, split, 400);
  if (split < M_PI / 2) band(split, M_PI / 2, 200);
  return sum / M_PI;
}

// Giesen's exact normalisation makes rho(V = N) = 1; so Sloan-Hoffman (n + 8) / (8 pi) gives
// (n + 8) (2^(-n/2) + n) / ((n + 2) (n + 4)) at normal incidence.
double furnaceNormalClosedForm(double n) {
  return (n + 8.0) * (std::exp2(-n / 2.0) + n) / ((n + 2.0) * (n + 4.0));
}

bool allFinite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool halfIsFinite(uint16_t h) { return (h & 0x7C00u) != 0x7C00u; }

}  // namespace

TEST_CASE("reference normalised Blinn-Phong passes the white furnace test", "[reference]") {
  const double powers[6] = {2, 8, 10, 64, 256, 2048};
  const double angles[5] = {0, 30, 60, 80, 89};
  double rho[6][5];
  for (int i = 0; i < 6; ++i)
    for (int a = 0; a < 5; ++a) rho[i][a] = furnace(powers[i], angles[a]);
  // SHADING_REFERENCE §1.6 table (3 decimals) for n = 2, 8, 64, 2048 (rows 0, 1, 3, 5 above).
  const struct Row {
    int i;
    double rho[5];
  } table[] = {{0, {1.042, 0.958, 0.729, 0.525, 0.428}},
               {1, {1.075, 0.880, 0.465, 0.222, 0.141}},
               {3, {1.027, 0.778, 0.281, 0.061, 0.019}},
               {5, {1.001, 0.751, 0.251, 0.031, 0.001}}};
  for (const Row& row : table)
    for (int a = 0; a < 5; ++a) {
      INFO("n = " << powers[row.i] << ", theta_v = " << angles[a] << ": rho = " << rho[row.i][a]);
      CHECK(std::fabs(rho[row.i][a] - row.rho[a]) <= 0.02 * row.rho[a] + 0.0006);  // 2 % + half a digit
    }
  for (int i = 0; i < 6; ++i) {
    INFO("n = " << powers[i]);
    CHECK(rho[i][0] == Approx(furnaceNormalClosedForm(powers[i])).epsilon(2e-3));
    for (int a = 0; a < 5; ++a) {
      CHECK(rho[i][a] <= 1.08);                   // Sloan-Hoffman exceeds 1 by at most 7.5 %
      if (a > 0) CHECK(rho[i][a] < rho[i][a - 1]);  // and falls towards grazing view
    }
  }
}

TEST_CASE("reference SG lobe stays within the tabulated error of pow", "[reference]") {
  // SHADING_REFERENCE §1.3, peak |exp2(k (x - 1)) - x^n| over [0, 1], column b = 1.
  const struct {
    double n, peak;
  } table[] = {{2, 0.092}, {4, 0.051}, {8, 0.027}, {10, 0.022}, {16, 0.014}, {64, 0.0036}, {2048, 1.1e-4}};
  const int samples = 400000;
  for (const auto& row : table) {
    double worst = 0.0;
    for (int i = 0; i <= samples; ++i) {
      const double x = double(i) / samples;
      const double sg = ref::specularLobe(x, row.n, SpecularModel::SphericalGaussian);
      const double exact = ref::specularLobe(x, row.n, SpecularModel::Exact);
      REQUIRE(exact == Approx(std::pow(x, row.n)).margin(1e-300));
      worst = std::fmax(worst, std::fabs(sg - exact));
    }
    INFO("n = " << row.n << ": max |SG - pow| = " << worst);
    CHECK(worst == Approx(row.peak).epsilon(0.05));
    CHECK(ref::specularLobe(1.0, row.n, SpecularModel::SphericalGaussian) == 1.0);
    CHECK(ref::specularLobe(1.0, row.n, SpecularModel::Exact) == 1.0);
  }
}

TEST_CASE("reference light exactly at the surface point gives a finite L := N result", "[reference]") {
  PlaneSceneParams p;
  p.material.albedo = {200, 200, 200};
  p.material.specular_albedo = 0;
  const GBuffer g = makePlaneGBuffer(p);
  const int x = 11, y = 7;
  const double R = 3.0;
  const LightList lights = single(makePointLight(pixelPositionWorld(g, x, y), glm::dvec3(1.0), 1.0, R));
  const ReferencePixel diffuse = shadeReferencePixel(g, lights, x, y, {});
  // d^2 ~ 0: att = 1/0.01 - 1/(0.01 + R^2), L = N so N.L = 1.
  const glm::dvec3 want = decodeAlbedo(p.material.albedo) * (100.0 - 1.0 / (0.01 + R * R));
  CHECK(diffuse.rgb.x == Approx(want.x).epsilon(1e-9));
  p.material.specular_albedo = 255;
  p.material.smoothness = 255;
  const GBuffer gs = makePlaneGBuffer(p);
  for (const SpecularModel model : {SpecularModel::Exact, SpecularModel::SphericalGaussian}) {
    const ReferencePixel spec = shadeReferencePixel(gs, lights, x, y, {model, 1});
    CHECK(allFinite(spec.rgb));
    CHECK(spec.rgb.x >= diffuse.rgb.x);
  }
}

TEST_CASE("reference L = -V gives zero specular and no NaN", "[reference]") {
  const glm::dvec3 N = glm::normalize(glm::dvec3(0.1, 0.2, 1.0));
  const glm::dvec3 V = glm::normalize(glm::dvec3(-0.3, 0.1, 1.0));
  for (const SpecularModel model : {SpecularModel::Exact, SpecularModel::SphericalGaussian}) {
    const glm::dvec3 f = ref::specularFactor(N, V, -V, glm::dvec3(1.0), 2048.0, model);
    CHECK(f == glm::dvec3(0.0));
  }
  // A back-lit translucent pixel with the light straight behind it along the view ray.
  PlaneSceneParams p;
  p.material.material_id = 3;
  p.material.material_param = 255;
  p.material.specular_albedo = 255;
  p.material.smoothness = 200;
  const GBuffer g = makePlaneGBuffer(p);
  const int x = 20, y = 4;
  const glm::dvec3 P = pixelPositionWorld(g, x, y);
  const glm::dvec3 view = glm::normalize(p.eye - P);
  const LightList lights = single(makePointLight(P - 0.5 * view, glm::dvec3(1.0), 5.0, 4.0));
  p.material.specular_albedo = 0;
  const GBuffer g_nospec = makePlaneGBuffer(p);
  for (const SpecularModel model : {SpecularModel::Exact, SpecularModel::SphericalGaussian}) {
    const ReferencePixel a = shadeReferencePixel(g, lights, x, y, {model, 1});
    const ReferencePixel b = shadeReferencePixel(g_nospec, lights, x, y, {model, 1});
    CHECK(allFinite(a.rgb));
    CHECK(a.rgb.x > 0.0);    // translucency lights it
    CHECK(a.rgb == b.rgb);   // the specular term is exactly 0
  }
}

TEST_CASE("reference huge intensity at the n = 2048 mirror direction clamps to 65504", "[reference]") {
  PlaneSceneParams p;
  p.width = 16;
  p.height = 12;
  p.material.specular_albedo = 255;
  p.material.smoothness = 255;
  const GBuffer g = makePlaneGBuffer(p);
  const int x = 5, y = 8;
  const glm::dvec3 P = pixelPositionWorld(g, x, y);
  const glm::dvec3 N = decodeNormal(p.material.normal);
  const glm::dvec3 V = glm::normalize(p.eye - P);
  const glm::dvec3 mirror = 2.0 * glm::dot(N, V) * N - V;
  const LightList lights = single(makePointLight(P + 0.7 * mirror, glm::dvec3(1.0), 1e8, 2.0));
  for (const SpecularModel model : {SpecularModel::Exact, SpecularModel::SphericalGaussian}) {
    const ReferenceOptions opt{model, 2};
    const ReferencePixel px = shadeReferencePixel(g, lights, x, y, opt);
    CHECK(allFinite(px.rgb));
    CHECK(px.rgb.x > 65504.0);
    HdrImage img;
    ReferenceStats st;
    std::string err;
    REQUIRE(renderReference(g, lights, opt, &img, &st, &err));
    const uint16_t* o = &img.rgba[4 * g.index(x, y)];
    CHECK(o[0] == 0x7BFF);
    CHECK(o[1] == 0x7BFF);
    CHECK(o[2] == 0x7BFF);
    CHECK(o[3] == 0x3C00);
    for (const uint16_t h : img.rgba) REQUIRE(halfIsFinite(h));
  }
}

TEST_CASE("reference random G-buffer bytes and degenerate lights never give NaN or Inf", "[reference]") {
  const Camera cam = makePerspectiveCamera({1, 2, 6}, {0, 0, 0}, {0, 1, 0}, 70.0, 4.0 / 3.0, 0.05, 50.0);
  GBuffer g = makeGBuffer(24, 18, cam, 3.0);
  std::mt19937 rng(7);
  for (size_t i = 0; i < g.pixelCount(); ++i) {
    g.gb0[i] = rng();
    g.gb1[i] = rng();
    g.gb2[i] = rng();
    g.gb3[i] = rng();
    const uint32_t r = rng();
    g.z[i] = (i % 7 == 0) ? (0xFFFFFF00u | (r & 0xFFu)) : r % 0xFFFFFF00u;  // sky or any geometry depth
  }
  LightList lights;
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 40; ++k) {
    const glm::dvec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    lights.lights.push_back(makePointLight(a, glm::dvec3(1.0), 1e8, 2.0 + k % 5));
    lights.lights.push_back(makeSpotLight(a, b - a, 30.0 + k, 30.0 - (k % 3) * 15.0, glm::dvec3(1.0), 1e7, 8.0));
    lights.lights.push_back(makeLineLight(a, k % 2 ? a : b, glm::dvec3(2.0, 1.0, 0.5), 1e6, 5.0));
  }
  lights.lights.push_back(makePointLight({0, 0, 0}, glm::dvec3(1.0), 1.0, 0.0));  // R = 0: dropped
  for (const SpecularModel model : {SpecularModel::Exact, SpecularModel::SphericalGaussian}) {
    HdrImage img;
    ReferenceStats st;
    std::string err;
    REQUIRE(renderReference(g, lights, {model, 2}, &img, &st, &err));
    for (const uint16_t h : img.rgba) REQUIRE(halfIsFinite(h));
    for (int y = 0; y < g.height; y += 2)
      for (int x = 0; x < g.width; x += 2) REQUIRE(allFinite(shadeReferencePixel(g, lights, x, y, {model, 1}).rgb));
  }
}
