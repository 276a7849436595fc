// tests/test_reference_masks.cpp — reference clip planes, stencil masks, sky pixels and statistics.
#include <cmath>

#include <catch2/catch.hpp>

#include "reference/reference_shader.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::test;

namespace {

PlaneSceneParams litPlane() {
  PlaneSceneParams p;
  p.material.albedo = {200, 150, 100};
  p.material.irradiance = {30, 40, 50};  // non-zero ambient, so "no light" is not just zero
  p.material.specular_albedo = 100;
  p.material.smoothness = 120;
  return p;
}

}  // namespace

TEST_CASE("reference clip plane removes the light exactly on the excluded side", "[reference]") {
  const PlaneSceneParams p = litPlane();
  const GBuffer g = makePlaneGBuffer(p);
  const Light open = makePointLight({0.2, 0.1, 1.0}, {1, 1, 1}, 3.0, 10.0);
  Light clipped = open;
  clipped.num_clip_planes = 1;
  clipped.clip_planes[0] = glm::dvec4(0.6, -0.8, 0.0, 0.3);  // lit where 0.6 x - 0.8 y + 0.3 >= 0
  int kept = 0, removed = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const glm::dvec3 P = pixelPositionWorld(g, x, y);
      const double side = 0.6 * P.x - 0.8 * P.y + 0.3;
      if (std::fabs(side) < 1e-6) continue;  // too close to the plane to decide independently
      const glm::dvec3 c = shadeReferencePixel(g, single(clipped), x, y, {}).rgb;
      if (side > 0) {
        REQUIRE(c == shadeReferencePixel(g, single(open), x, y, {}).rgb);
        ++kept;
      } else {
        REQUIRE(c == shadeReferencePixel(g, LightList{}, x, y, {}).rgb);
        ++removed;
      }
    }
  CHECK(kept > 50);
  CHECK(removed > 50);
}

TEST_CASE("reference clip planes are world-space with the camera far from the origin", "[reference]") {
  PlaneSceneParams p = litPlane();
  const glm::dvec3 shift(1e5, -2e5, 3e4);
  p.eye += shift;
  p.target += shift;
  p.plane_point += shift;
  const GBuffer g = makePlaneGBuffer(p);
  Light clipped = makePointLight(glm::dvec3(0.2, 0.1, 1.0) + shift, {1, 1, 1}, 3.0, 10.0);
  clipped.num_clip_planes = 1;
  const glm::dvec3 n(0.0, 1.0, 0.0);
  clipped.clip_planes[0] = glm::dvec4(n, -glm::dot(n, shift));  // lit where world y >= shift.y
  int kept = 0, removed = 0;
  const glm::dvec3 none = shadeReferencePixel(g, LightList{}, 0, 0, {}).rgb;
  for (int y = 1; y < g.height; y += 2) {
    const int x = 16;
    const glm::dvec3 c = shadeReferencePixel(g, single(clipped), x, y, {}).rgb;
    // The plane y = 0 (relative) is the screen's middle row: rows above are lit, rows below not.
    if (y < g.height / 2) {
      CHECK(c.x > none.x);
      ++kept;
    } else {
      CHECK(c == shadeReferencePixel(g, LightList{}, x, y, {}).rgb);
      ++removed;
    }
  }
  CHECK(kept > 3);
  CHECK(removed > 3);
}

TEST_CASE("reference stencil mask selects pixels by stencil bits", "[reference]") {
  PlaneSceneParams p = litPlane();
  p.material.stencil = 0b0100;
  const GBuffer g = makePlaneGBuffer(p);
  const int x = 15, y = 11;
  Light l = makePointLight({0.0, 0.0, 1.0}, {1, 1, 1}, 2.0, 6.0);
  const glm::dvec3 none = shadeReferencePixel(g, LightList{}, x, y, {}).rgb;
  const glm::dvec3 unmasked = shadeReferencePixel(g, single(l), x, y, {}).rgb;
  REQUIRE(unmasked.x > none.x);
  l.stencil_mask = 0b0100;
  CHECK(shadeReferencePixel(g, single(l), x, y, {}).rgb == unmasked);
  l.stencil_mask = 0b1000;
  CHECK(shadeReferencePixel(g, single(l), x, y, {}).rgb == none);
  l.stencil_mask = 0b1100;
  CHECK(shadeReferencePixel(g, single(l), x, y, {}).rgb == unmasked);
  l.stencil_mask = 0;
  CHECK(shadeReferencePixel(g, single(l), x, y, {}).rgb == unmasked);
}

TEST_CASE("reference sky pixels are transparent black and geometry at the far depth is lit", "[reference]") {
  const Camera cam = makePerspectiveCamera({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 60.0, 1.0, 0.1, 100.0);
  GBuffer g = makeGBuffer(4, 2, cam);
  SurfaceSample s;
  s.albedo = {255, 255, 255};
  s.irradiance = {255, 255, 255};
  for (int x = 0; x < 4; ++x) writePixel(&g, x, 0, s);
  g.z[g.index(0, 1)] = 0xFFFFFF00u;
  g.z[g.index(1, 1)] = 0xFFFFFFFFu;
  g.z[g.index(2, 1)] = 0xFFFFFF5Au;
  g.z[g.index(3, 1)] = 0xFFFFFEFFu;  // depth 0xFFFFFE: the last geometry value
  g.gb1[g.index(3, 1)] = packBytes(255, 255, 255, 0);
  g.gb3[g.index(3, 1)] = packBytes(255, 255, 255, 0);
  HdrImage img;
  ReferenceStats st;
  std::string err;
  REQUIRE(renderReference(g, LightList{}, {}, &img, &st, &err));
  CHECK(st.sky_pixels == 3);
  for (int x = 0; x < 3; ++x)
    for (int c = 0; c < 4; ++c) CHECK(img.rgba[4 * g.index(x, 1) + size_t(c)] == 0);
  for (int c = 0; c < 4; ++c) CHECK(img.rgba[4 * g.index(3, 1) + size_t(c)] == 0x3C00);  // 1 * 1 = 1.0
  CHECK_FALSE(shadeReferencePixel(g, LightList{}, 1, 1, {}).lit);
  CHECK(shadeReferencePixel(g, LightList{}, 3, 1, {}).lit);
}

TEST_CASE("reference statistics count lit light-pixels and unknown materials", "[reference]") {
  PlaneSceneParams p = litPlane();
  p.width = 40;
  p.height = 30;
  GBuffer g = makePlaneGBuffer(p);
  int unknown = 0;
  for (int x = 0; x < g.width; x += 3) {
    g.gb2[g.index(x, 7)] = packBytes(255, 0, 0, 9);
    ++unknown;
  }
  const Light l = makePointLight({0.5, -0.3, 0.4}, {1, 1, 1}, 1.0, 2.0);
  // att > 0 exactly where 1/(0.01 + d^2) > 1/(0.01 + R^2), i.e. d < R (N.L does not matter).
  uint64_t inside = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const glm::dvec3 d = pixelPositionWorld(g, x, y) - l.position;
      const double d2 = glm::dot(d, d);
      REQUIRE(std::fabs(d2 - 4.0) > 1e-9);  // no pixel sits on the radius
      inside += d2 < 4.0;
    }
  REQUIRE(inside > 100);
  for (const int workers : {1, 2, 3}) {
    HdrImage img;
    ReferenceStats st;
    std::string err;
    REQUIRE(renderReference(g, single(l), {SpecularModel::Exact, workers}, &img, &st, &err));
    CHECK(st.lit_light_pixels == inside);
    CHECK(st.unknown_material_pixels == uint64_t(unknown));
    CHECK(st.sky_pixels == 0);
    CHECK(st.seconds >= 0.0);
  }
}

TEST_CASE("reference rejects a singular camera", "[reference]") {
  GBuffer g = makeGBuffer(2, 2, Camera{});
  g.camera.world_to_ndc = glm::dmat4(0.0);
  HdrImage img;
  ReferenceStats st;
  std::string err;
  CHECK_FALSE(renderReference(g, LightList{}, {}, &img, &st, &err));
  CHECK_FALSE(err.empty());
}
