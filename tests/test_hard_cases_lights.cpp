// tests/test_hard_cases_lights.cpp — SHADING_REFERENCE §5 hard cases of lights, depth, culling and garbage input.
#include <cmath>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_setup.h"
#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::pipeline;
using namespace tileshade::test;

namespace {

// A lit, specular, mixed plane the light cases share (64x48: one tile, six subtiles).
GBuffer litPlane(int w = 64, int h = 48) {
  PlaneSceneParams p;
  p.width = w;
  p.height = h;
  p.material.albedo = {180, 150, 120};
  p.material.specular_albedo = 90;
  p.material.smoothness = 150;
  p.material.irradiance = {10, 10, 10};
  return makePlaneGBuffer(p);
}

RenderOptions cull(CullMode m) {
  RenderOptions o;
  o.cull = m;
  return o;
}

// Full culling equals no culling, bit for bit, and both match the reference.
void checkCullInvariantAndClose(const GBuffer& g, const LightList& l) {
  const Rendered r = renderBoth(g, l);
  checkClose(r);
  const HdrImage none = renderUber(g, l, cull(CullMode::None));
  INFO("first difference full vs none: " << firstDifference(r.uber, none));
  CHECK(differingPixels(r.uber, none) == 0);
}

bool finite(const float* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace

// Lights at the reader's limits: radius 1e6, intensity 1e8, coordinates 1e9, colour overflow.
LightList hugeLights() {
  LightList l;
  l.lights.push_back(makePointLight({5e5, 0.0, 0.0}, {1e300, 1.0, 1.0}, kMaxLightIntensity, kMaxLightRadius));
  l.lights.push_back(makeSpotLight({0.0, 0.0, kMaxCoordinate}, {0, 0, -1}, 0.0, 180.0, {1, 1, 1}, 1e8, kMaxLightRadius));
  l.lights.push_back(makeLineLight({-kMaxCoordinate, 0, 1}, {kMaxCoordinate, 0, 1}, {1, 1, 1}, 1e8, 2.0));
  return l;
}

TEST_CASE("hard case 9: huge but finite light parameters set up finite kernel lights and images", "[hard-case]") {
  const LightList l = hugeLights();
  const GBuffer g = litPlane();
  FrameSetup setup;
  std::string err;
  REQUIRE(prepareFrame(g, l, &setup, &err, false));
  int n = 0;
  for (const auto& list : setup.lights)
    for (const FrameLight& f : list) {
      ++n;
      const ts_Light& k = f.kernel;
      CHECK(finite(k.pos, 3));
      CHECK(finite(k.color, 3));
      CHECK(finite(k.axis, 3));
      CHECK(std::isfinite(k.threshold));
      CHECK(k.threshold < 0.0f);
      CHECK(std::isfinite(k.spot_scale));
      CHECK(std::isfinite(k.spot_offset));
      CHECK(std::isfinite(k.line_inv_len2));
      CHECK(std::isfinite(f.sphere_radius));
      for (int c = 0; c < 3; ++c) CHECK(k.color[c] <= 1e8f);  // radiance clamped, even 1e300 * 1e8
    }
  CHECK(n == 3);
  const HdrImage uber = renderUber(g, l);
  CHECK(nonFiniteWords(uber) == 0);
  CHECK(negativeWords(uber) == 0);
}

TEST_CASE("hard case 9: huge but finite lights shade as the reference", "[hard-case]") {
  const LightList all = hugeLights();
  const GBuffer g = litPlane();
  for (size_t i = 0; i < all.lights.size(); ++i) {
    DYNAMIC_SECTION("light " << i) {
      const Rendered r = renderBoth(g, single(all.lights[i]));
      INFO("differing pixels " << differingPixels(r.uber, r.ref) << ", first (uber, reference): " << firstDifference(r.uber, r.ref));
      checkClose(r);
    }
  }
  // Long line lights through the view: the closest point A + t AB must not lose the pixel.
  for (const double half : {1e2, 1e4, 1e6}) {
    DYNAMIC_SECTION("line of half-length " << half) {
      const Rendered r = renderBoth(g, single(makeLineLight({-half, 0, 1}, {half, 0, 1}, {1, 1, 1}, 1.0, 2.0)));
      INFO("differing pixels " << differingPixels(r.uber, r.ref) << ", first (uber, reference): " << firstDifference(r.uber, r.ref));
      checkClose(r);
    }
  }
}

TEST_CASE("hard case 9: the lights reader rejects NaN, Inf and overflowing numbers", "[hard-case]") {
  for (const char* bad : {"NaN", "nan", "Infinity", "-Infinity", "1e400", "-1e999"}) {
    DYNAMIC_SECTION("token " << bad) {
      const std::string doc = std::string(R"({"lights": [{"type": "point", "position": [0, )") + bad +
                              R"(, 0], "color": [1, 1, 1], "intensity": 1, "radius": 5}]})";
      LightList out;
      std::string e;
      CHECK_FALSE(parseLightsJson(doc, "l.json", &out, &e));
      CHECK_FALSE(e.empty());
    }
  }
}

TEST_CASE("hard case 10: huge intensities up to 1e8 are finite, clamped at 65504 and monotone", "[hard-case]") {
  const GBuffer g = litPlane();
  for (const bool sg : {false, true}) {
    HdrImage prev;
    int saturated = 0;
    for (double I = 1.0; I <= 1e8; I *= 10.0) {
      const Rendered r = renderBoth(g, single(makePointLight({0.2, -0.1, 1.0}, {1.0, 0.5, 0.25}, I, 8.0)), sg);
      checkClose(r);
      if (!prev.rgba.empty())
        for (size_t i = 0; i < r.uber.rgba.size(); ++i) CHECK(halfToFloat(r.uber.rgba[i]) >= halfToFloat(prev.rgba[i]));
      saturated = 0;
      for (uint16_t w : r.uber.rgba) saturated += w == 0x7BFFu;
      prev = r.uber;
    }
    CHECK(saturated > 0);  // at 1e8 the clamp is reached
  }
}

TEST_CASE("hard case 12: depth at the sky threshold; all-sky tiles are skipped", "[hard-case]") {
  GBuffer g = litPlane(128, 64);  // two tiles
  // Left tile: all sky, with stencil bits set; right tile: far-plane geometry and sky words.
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 128; ++x) {
      uint32_t& z = g.z[g.index(x, y)];
      if (x < 64) z = 0xFFFFFF00u | uint32_t((x * 7 + y) & 0xFF);
      else if ((x + y) % 3 == 0) z = 0xFFFFFEFFu;  // depth24 0xFFFFFE, stencil 0xFF: geometry, lit
      else if ((x + y) % 3 == 1) z = 0xFFFFFF00u;  // the smallest sky word
    }
  const LightList l = single(makePointLight({0.0, 0.0, -50.0}, {1, 1, 1}, 1e5, 500.0));
  FrameStats st;
  const HdrImage uber = renderUber(g, l, {}, &st);
  CHECK(st.tiles == 2);
  CHECK(st.tiles_all_sky == 1);
  int far_lit = 0;
  for (size_t i = 0; i < g.pixelCount(); ++i) {
    const uint16_t* p = &uber.rgba[4 * i];
    if (g.z[i] >= kSkyThreshold) {
      CHECK((p[0] == 0 && p[1] == 0 && p[2] == 0 && p[3] == 0));
    } else {
      CHECK(p[3] == 0x3C00u);
      far_lit += g.z[i] == 0xFFFFFEFFu && p[0] != 0;
    }
  }
  CHECK(far_lit > 0);
  checkClose(renderBoth(g, l));
}

TEST_CASE("hard case 13: degenerate spot cones are finite, match the reference and cull safely", "[hard-case]") {
  const GBuffer g = litPlane();
  const std::pair<double, double> cones[] = {{20, 20}, {40, 20}, {0, 0}, {10, 0}, {89.9, 90}, {30, 90},
                                             {90, 120}, {170, 180}, {180, 180}, {0, 180}, {1, 1.5}};
  for (const auto& [inner, outer] : cones) {
    DYNAMIC_SECTION("inner " << inner << " outer " << outer) {
      const LightList l = single(makeSpotLight({0.1, 0.0, 1.2}, {0.2, 0.1, -1.0}, inner, outer, {1, 1, 1}, 6.0, 5.0));
      checkCullInvariantAndClose(g, l);
    }
  }
  const HdrImage ambient = renderUber(g, LightList{});
  SECTION("outer 0 is a ray: no pixel centre is lit") {
    CHECK(differingPixels(renderUber(g, single(makeSpotLight({0.1, 0, 1.2}, {0, 0, -1}, 0, 0, {1, 1, 1}, 6, 5))), ambient) == 0);
  }
  SECTION("inner = outer = 180 with the axis sideways shades as the point light") {
    const Light spot = makeSpotLight({0.1, 0.0, 1.2}, {1.0, 0.0, 0.0}, 180, 180, {1, 1, 1}, 6.0, 5.0);
    const HdrImage point = renderUber(g, single(makePointLight(spot.position, spot.color, 6.0, 5.0)));
    CHECK(differingPixels(renderUber(g, single(spot)), point) == 0);
  }
}

TEST_CASE("hard case 14: a zero-length line light shades exactly as the point light at its start", "[hard-case]") {
  const GBuffer g = litPlane();
  const glm::dvec3 A(0.3, -0.2, 0.8);
  const HdrImage point = renderUber(g, single(makePointLight(A, {1.0, 0.7, 0.4}, 3.0, 4.0)));
  for (const double len : {0.0, 1e-7}) {  // 1e-7: below the 1e-12 squared-length guard
    DYNAMIC_SECTION("length " << len) {
      const LightList line = single(makeLineLight(A, A + glm::dvec3(len, 0, 0), {1.0, 0.7, 0.4}, 3.0, 4.0));
      const Rendered r = renderBoth(g, line);
      checkClose(r);
      INFO("first difference: " << firstDifference(r.uber, point));
      CHECK(differingPixels(r.uber, point) == 0);
    }
  }
}

TEST_CASE("hard case 15: the camera inside a light, and lights crossing the near plane", "[hard-case]") {
  const GBuffer g = litPlane();
  const glm::dvec3 eye = cameraPosition(g.camera);  // (0, 0, 5), looking down -z, near 0.1
  const Light lights[] = {
      makePointLight(eye, {1, 1, 1}, 5.0, 10.0),                                  // at the eye
      makePointLight(eye + glm::dvec3(0, 0, -0.05), {1, 0.8, 0.6}, 5.0, 8.0),      // straddles the near plane
      makePointLight(eye + glm::dvec3(0.3, 0, 0.5), {0.6, 0.8, 1}, 5.0, 6.0),      // behind the camera
      makeSpotLight(eye + glm::dvec3(0, 0, 0.2), {0, 0, -1}, 10, 20, {1, 1, 1}, 30.0, 9.0),
      makeLineLight(eye + glm::dvec3(-2, 0, 0.5), eye + glm::dvec3(2, 0, -0.5), {1, 1, 1}, 4.0, 6.0)};
  for (size_t i = 0; i < std::size(lights); ++i) {
    DYNAMIC_SECTION("light " << i) { checkCullInvariantAndClose(g, single(lights[i])); }
  }
}

TEST_CASE("hard case 16: opposing normals inside subtiles: cone culling on and off identical", "[hard-case]") {
  PlaneSceneParams p;
  p.width = 128;
  p.height = 64;
  p.keep_material_normal = true;
  GBuffer g = makePlaneGBuffer(p);
  fillGBuffer(&g, [&](int x, int y, const Ray& ray) {
    SurfaceSample s;
    s.position = *intersectPlane(ray, p.plane_point, p.plane_normal);
    const double sign = x < 64 ? ((x + y) % 2 ? 1.0 : -1.0) : (x % 32 < 16 ? 1.0 : -1.0);  // checker / halves
    s.normal = encodeNormal(sign * glm::dvec3(0.1 * std::sin(0.3 * x), 0.1 * std::cos(0.2 * y), 1.0));
    s.specular_albedo = 80;
    s.smoothness = 120;
    return s;
  });
  LightList l;
  l.lights.push_back(makePointLight({0.5, 0.2, 1.0}, {1, 1, 1}, 3.0, 4.0));    // in front
  l.lights.push_back(makePointLight({-0.5, -0.2, -1.0}, {1, 0.5, 0.2}, 3.0, 4.0));  // behind the plane
  l.lights.push_back(makeLineLight({-3, 0, -0.5}, {3, 0, -0.5}, {0.2, 0.5, 1}, 2.0, 2.0));
  const Rendered r = renderBoth(g, l);
  checkClose(r);
  const HdrImage sub = renderUber(g, l, cull(CullMode::Subtile));
  INFO("first difference full vs subtile: " << firstDifference(r.uber, sub));
  CHECK(differingPixels(r.uber, sub) == 0);
}

TEST_CASE("hard case 17: large spheres near tile corners: cull full equals cull none", "[hard-case]") {
  const GBuffer g = litPlane(192, 128);  // 3 x 2 tiles
  LightList l;
  const glm::dvec3 eye = cameraPosition(g.camera);
  for (const auto& [x, y] : {std::pair{64, 64}, std::pair{128, 64}, std::pair{63, 63}, std::pair{128, 0}}) {
    const glm::dvec3 P = pixelPositionWorld(g, x, y), toward = glm::normalize(eye - P);
    l.lights.push_back(makePointLight(P + 0.02 * toward, {1, 0.9, 0.8}, 1.0, 1.5));   // big, centred on a corner
    l.lights.push_back(makePointLight(P + 0.999 * toward, {0.3, 0.6, 1}, 4.0, 1.0));  // grazes the corner only
    l.lights.push_back(makeSpotLight(P + 1.2 * toward, -toward, 5, 8, {1, 1, 1}, 10.0, 1.25));
  }
  checkCullInvariantAndClose(g, l);
  FrameStats full, none;
  renderUber(g, l, {}, &full);
  renderUber(g, l, cull(CullMode::None), &none);
  CHECK(full.subtile_light_refs < none.subtile_light_refs);  // culling did remove some pairs
}

TEST_CASE("hard case 18: radius 0 (or negative) lights are dropped and never contribute", "[hard-case]") {
  const GBuffer g = litPlane();
  const LightList base = single(makePointLight({0.2, 0.1, 1.0}, {1, 1, 1}, 2.0, 3.0));
  LightList with = base;
  const glm::dvec3 P = pixelPositionWorld(g, 32, 24);
  with.lights.push_back(makePointLight(P, {1, 1, 1}, 1e8, 0.0));            // at the surface, R = 0
  with.lights.push_back(makeSpotLight(P + glm::dvec3(0, 0, 0.1), {0, 0, -1}, 10, 80, {1, 1, 1}, 1e8, 0.0));
  with.lights.push_back(makeLineLight(P, P + glm::dvec3(1, 0, 0), {1, 1, 1}, 1e8, -1.0));
  FrameStats st;
  const HdrImage a = renderUber(g, with, {}, &st);
  CHECK(differingPixels(a, renderUber(g, base)) == 0);
  CHECK(differingPixels(renderRef(g, with), renderRef(g, base)) == 0);
  CHECK(st.lights_in_file == 4);
  CHECK(st.lights_visible == 1);
}

TEST_CASE("hard case 20: random G-buffer words everywhere never produce NaN or Inf", "[hard-case]") {
  GBuffer g = litPlane(192, 128);
  std::mt19937 rng(20);
  for (size_t i = 0; i < g.pixelCount(); ++i) {
    g.gb0[i] = rng(), g.gb1[i] = rng(), g.gb2[i] = rng(), g.gb3[i] = rng();
    g.z[i] = rng() % 5 == 0 ? 0xFFFFFF00u | (rng() & 0xFF) : rng() % 0xFFFFFF00u;
  }
  g.irradiance_scale = 3.0;
  LightList l;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 60; ++i) {
    const glm::dvec3 pos(3 * u(rng), 3 * u(rng), 2.0 * u(rng) - 2.0), d(u(rng), u(rng), u(rng) - 0.5);
    Light L = i % 3 == 0   ? makePointLight(pos, {1, 1, 1}, 50.0 * (1 + u(rng)), 2.0 + 50.0 * (1 + u(rng)))
              : i % 3 == 1 ? makeSpotLight(pos, d, 90 * (1 + u(rng)), 90 * (1 + u(rng)), {1, 0.5, 0.2}, 80.0, 60.0)
                           : makeLineLight(pos, pos + 3.0 * d, {0.2, 0.5, 1}, 40.0, 40.0);
    L.stencil_mask = uint8_t(i % 4 == 0 ? rng() : 0);
    L.diffuse_only = i % 5 == 0;
    if (i % 6 == 0) L.num_clip_planes = 1, L.clip_planes[0] = {u(rng), u(rng), u(rng), u(rng)};
    l.lights.push_back(L);
  }
  for (const bool sg : {false, true}) {
    const Rendered r = renderBoth(g, l, sg);  // checks finite and non-negative
    for (size_t i = 0; i < g.pixelCount(); ++i)
      CHECK(r.uber.rgba[4 * i + 3] == (g.z[i] >= kSkyThreshold ? 0u : 0x3C00u));
    WARN("random G-buffer, " << (sg ? "sg" : "exact") << ": p99 rel " << r.cmp.p99_rel << ", max rel " << r.cmp.max_rel);
    checkClose(r, 1e-3, 5e-2);
    const HdrImage none = renderUber(g, l, sg ? sgOptions(cull(CullMode::None)) : cull(CullMode::None));
    INFO("first difference full vs none: " << firstDifference(r.uber, none));
    CHECK(differingPixels(r.uber, none) == 0);
  }
}

TEST_CASE("a scene 1e5 units from the origin shades like the same scene at the origin", "[hard-case]") {
  const glm::dvec3 off(1e5, -1e5, 1e5);
  auto build = [](const glm::dvec3& o, LightList* lights) {
    const Camera cam = makePerspectiveCamera(o + glm::dvec3(0.5, 1.5, 4.0), o + glm::dvec3(0, 0, 0), {0, 1, 0}, 60.0,
                                             128.0 / 96.0, 0.1, 100.0);
    GBuffer g = makeGBuffer(128, 96, cam);
    fillGBuffer(&g, [&](int x, int y, const Ray& ray) {
      SurfaceSample s;
      const auto hit = intersectPlane(ray, o, {0, 1, 0});
      s.sky = !hit;
      if (hit) s.position = *hit;
      s.normal = encodeNormal({0.2 * std::sin(0.4 * x), 1.0, 0.2 * std::cos(0.3 * y)});
      s.specular_albedo = 120;
      s.smoothness = uint8_t(x * 2);
      s.albedo = {200, 160, 120};
      return s;
    });
    lights->lights = {makePointLight(o + glm::dvec3(0.3, 0.5, 0.2), {1, 1, 1}, 3.0, 3.0),
                      makeSpotLight(o + glm::dvec3(-0.5, 2, 0), {0.2, -1, 0}, 15, 35, {1, 0.8, 0.6}, 8, 5),
                      makeLineLight(o + glm::dvec3(-2, 0.2, -1), o + glm::dvec3(2, 0.2, -1), {0.5, 0.7, 1}, 2, 1.5)};
    return g;
  };
  LightList l0, l1;
  const GBuffer g0 = build(glm::dvec3(0.0), &l0), g1 = build(off, &l1);
  // The shaders work in camera-relative space from the in-memory double camera, so the only
  // difference is double rounding (~1e5 * 2^-53 ~ 1e-11 units) before the float conversion: far
  // below float resolution, so at most a rare one-ulp flip of a depth code or of a float input.
  // A G-buffer file stores the matrices as float32: 1e5 * 2^-24 ~ 6e-3 units, which this test avoids.
  const HdrImage a = renderUber(g0, l0), b = renderUber(g1, l1);
  const CompareResult c = compare(a, b);
  WARN("origin vs 1e5 offset: differing pixels " << differingPixels(a, b) << " of " << g0.pixelCount() << ", max rel " << c.max_rel);
  CHECK(differingPixels(a, b) <= int64_t(g0.pixelCount() / 1000));
  CHECK(c.max_rel <= 2e-3);  // at most one or two fp16 ulps where anything differs
  CHECK(c.pixels_above_floor > int64_t(g0.pixelCount() / 2));
  checkClose(renderBoth(g1, l1));
}
