// tests/test_reference_symmetry.cpp — a scene mirrored in x renders to the mirrored image.
#include <cstdlib>
#include <random>

#include <catch2/catch.hpp>

#include "reference/reference_shader.h"
#include "scene/camera.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::test;

namespace {

const glm::dmat4 kFlipX = glm::dmat4(glm::dvec4(-1, 0, 0, 0), glm::dvec4(0, 1, 0, 0), glm::dvec4(0, 0, 1, 0),
                                     glm::dvec4(0, 0, 0, 1));

// Mirror world x -> -x: columns reversed, normal x byte -> 255 - b (decodes to the negated
// component), camera matrices conjugated (world flip on the right, camera/NDC flip on the left so
// that the mirrored point lands in the mirrored column at the same depth), lights' x negated.
GBuffer mirrorGBuffer(const GBuffer& g) {
  GBuffer m = g;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t src = g.index(g.width - 1 - x, y), dst = g.index(x, y);
      m.gb0[dst] = (g.gb0[src] & ~0xFFu) | (255u - (g.gb0[src] & 0xFFu));
      m.gb1[dst] = g.gb1[src];
      m.gb2[dst] = g.gb2[src];
      m.gb3[dst] = g.gb3[src];
      m.z[dst] = g.z[src];
    }
  m.camera.world_to_camera = kFlipX * g.camera.world_to_camera * kFlipX;
  m.camera.world_to_ndc = kFlipX * g.camera.world_to_ndc * kFlipX;
  return m;
}

LightList mirrorLights(const LightList& lights) {
  LightList m = lights;
  for (Light& l : m.lights) {
    l.position.x = -l.position.x;
    l.end.x = -l.end.x;
    l.direction.x = -l.direction.x;
    for (int i = 0; i < l.num_clip_planes; ++i) l.clip_planes[i].x = -l.clip_planes[i].x;
  }
  return m;
}

GBuffer asymmetricScene() {
  const Camera cam = makePerspectiveCamera({0.7, 2.5, 6.0}, {-0.5, 0.0, 0.0}, {0, 1, 0}, 65.0, 1.4, 0.1, 50.0);
  GBuffer g = makeGBuffer(49, 35, cam, 1.5);
  fillGBuffer(&g, [](int x, int y, const Ray& ray) {
    SurfaceSample s;
    const glm::dvec3 wall_n = glm::normalize(glm::dvec3(0.4, 0.1, 1.0));
    const auto floor = intersectPlane(ray, {0, 0, 0}, {0, 1, 0});
    const auto wall = intersectPlane(ray, {0, 0, -2}, wall_n);
    if (!floor && !wall) return SurfaceSample{true};
    const bool use_wall = wall && (!floor || glm::length(*wall - ray.origin) < glm::length(*floor - ray.origin));
    s.position = use_wall ? *wall : *floor;
    if (glm::length(s.position - ray.origin) > 30.0) return SurfaceSample{true};
    s.normal = encodeNormal(use_wall ? wall_n : glm::dvec3(0.15, 1.0, -0.05));
    s.albedo = {uint8_t(40 + x * 4), uint8_t(200 - y * 3), uint8_t(90 + (x * y) % 100)};
    s.material_id = uint8_t((x / 5 + y / 4) % 7);
    s.material_param = uint8_t(x * 5 + y);
    s.specular_albedo = uint8_t((x * 11) % 256);
    s.smoothness = uint8_t((y * 13 + x) % 256);
    s.irradiance = {uint8_t(x), uint8_t(y), 10};
    s.stencil = uint8_t(1u << (y % 3));
    return s;
  });
  return g;
}

LightList someLights() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0), r(0.5, 4.0);
  LightList lights;
  for (int k = 0; k < 30; ++k) {
    const glm::dvec3 a(u(rng), 0.2 + std::abs(u(rng)) * 0.5, u(rng) * 0.6);
    Light l = k % 3 == 0 ? makePointLight(a, {1, 0.8, 0.6}, 3.0, r(rng))
            : k % 3 == 1 ? makeSpotLight(a, glm::dvec3(u(rng), -2.0, u(rng)), 15.0, 35.0, {0.6, 0.8, 1}, 5.0, 2 * r(rng))
                         : makeLineLight(a, a + glm::dvec3(u(rng), 0.3, u(rng)) * 0.4, {1, 1, 1}, 2.0, r(rng));
    if (k % 4 == 0) {
      l.num_clip_planes = 1;
      l.clip_planes[0] = glm::dvec4(0.8, 0.0, 0.6, -0.1 * k);
    }
    l.stencil_mask = uint8_t(k % 5 == 1 ? 0b010 : 0);
    lights.lights.push_back(l);
  }
  return lights;
}

}  // namespace

TEST_CASE("reference scene mirrored in x renders to the mirrored image", "[reference]") {
  // Tolerance: the mirrored frame runs the same formulas with x negated, but not the same
  // floating-point operations (the NDC x of the mirrored pixel is computed as 2(W-x-0.5)/W - 1,
  // not as -(2(x+0.5)/W - 1), and the inverted camera matrices round differently), so the double
  // results differ by ~1e-15 relative. fp16 rounding maps both to the same half except when a value
  // lies within that distance of a rounding boundary: then they differ by exactly 1 ulp. Expect
  // almost all channels bit-identical and none more than 1 ulp apart.
  const GBuffer g = asymmetricScene();
  const LightList lights = someLights();
  const GBuffer gm = mirrorGBuffer(g);
  const LightList lm = mirrorLights(lights);
  for (const SpecularModel model : {SpecularModel::Exact, SpecularModel::SphericalGaussian}) {
    HdrImage a, b;
    ReferenceStats sa, sb;
    std::string err;
    REQUIRE(renderReference(g, lights, {model, 2}, &a, &sa, &err));
    REQUIRE(renderReference(gm, lm, {model, 2}, &b, &sb, &err));
    CHECK(sa.lit_light_pixels > 1000);
    CHECK(sa.lit_light_pixels == sb.lit_light_pixels);
    CHECK(sa.sky_pixels == sb.sky_pixels);
    int identical = 0, one_ulp = 0, worse = 0, nonzero = 0;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x)
        for (int c = 0; c < 4; ++c) {
          const int ha = a.rgba[4 * g.index(x, y) + size_t(c)];
          const int hb = b.rgba[4 * g.index(g.width - 1 - x, y) + size_t(c)];
          nonzero += ha != 0;
          const int d = std::abs(ha - hb);  // values are non-negative: bit distance = ulp distance
          (d == 0 ? identical : d == 1 ? one_ulp : worse)++;
        }
    CHECK(worse == 0);
    CHECK(one_ulp * 100 <= identical);
    CHECK(nonzero > g.width * g.height * 2);
  }
}
