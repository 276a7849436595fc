// tests/test_hard_cases.cpp — SHADING_REFERENCE §5 hard cases of the surface and BRDF (uber vs reference).
#include <cmath>

#include <catch2/catch.hpp>

#include "master_shader/shading_constants.h"
#include "overlay_runtime/scoped_mxcsr.h"
#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::pipeline;
using namespace tileshade::test;

namespace {

const glm::dvec3 kV(0.0, 0.0, 1.0);  // the view vector of orthoPixel()

double att(double d2, double R) { return std::fmax(0.0, 1.0 / (0.01 + d2) - 1.0 / (0.01 + R * R)); }
double power(uint8_t smoothness) { return std::exp2(1.0 + 10.0 * smoothness / 255.0); }

// Standard material, one light, from the formulas of docs/shading.md §4 (not from the reference):
// A sat(N.L) Li + F K D sat(N.L) Li, D exact x^n or SG exp2(k (x - 1)), no ambient (E = 0).
glm::dvec3 standardClosedForm(const SurfaceSample& s, const glm::dvec3& N, const glm::dvec3& V, const glm::dvec3& L,
                              const glm::dvec3& Li, bool sg = false) {
  const glm::dvec3 A = decodeAlbedo(s.albedo);
  const double nl = std::fmin(std::fmax(glm::dot(N, L), 0.0), 1.0);
  glm::dvec3 rgb = A * nl * Li;
  const double f0 = s.specular_albedo / 255.0;
  if (f0 > 0.0) {
    const glm::dvec3 H = glm::normalize(L + V);
    const double x = std::fmin(std::fmax(glm::dot(N, H), 0.0), 1.0), c = std::fmin(std::fmax(glm::dot(V, H), 0.0), 1.0);
    const double n = power(s.smoothness);
    const double D = sg ? std::exp2((n + 1.0) / std::log(2.0) * (x - 1.0)) : (x > 0.0 ? std::pow(x, n) : 0.0);
    const double F = f0 + (1.0 - f0) * std::pow(1.0 - c, 5.0);
    rgb += F * (n + 8.0) / 8.0 * D * nl * Li;
  }
  return rgb;
}

void checkPixelNear(const glm::dvec4& got, const glm::dvec3& want, double rel) {
  INFO("got " << got.r << " " << got.g << " " << got.b << ", want " << want.r << " " << want.g << " " << want.b);
  CHECK(pixelRel(got, glm::dvec4(want, 1.0), 1e-30) <= rel);
  CHECK(got.a == 1.0);
}

glm::dvec3 reflectV(const glm::dvec3& N, const glm::dvec3& V) { return 2.0 * glm::dot(N, V) * N - V; }

}  // namespace

TEST_CASE("hard case 1: a light exactly at the surface point shades with L = N, finite", "[hard-case]") {
  SurfaceSample s;
  s.normal = {200, 100, 230};  // tilted ~35 degrees from V, so L = N differs clearly from L = +-V
  s.smoothness = 128;
  s.albedo = {128, 200, 64};
  s.specular_albedo = 128;
  const GBuffer g = orthoPixel(s);
  const glm::dvec3 P = pixelPositionWorld(g, 0, 0);
  REQUIRE(P.x == 0.0);
  REQUIRE(P.y == 0.0);
  const double R = 1.0;
  const Light l = makePointLight(P, {1.0, 0.8, 0.6}, 0.1, R);
  const glm::dvec3 N = decodeNormal(s.normal);
  const glm::dvec3 want = standardClosedForm(s, N, kV, N, glm::dvec3(0.1, 0.08, 0.06) * att(0.0, R));
  for (const bool sg : {false, true}) {
    const Rendered r = renderBoth(g, single(l), sg);
    checkPixelNear(pixel(r.uber, 0, 0), standardClosedForm(s, N, kV, N, glm::dvec3(0.1, 0.08, 0.06) * att(0.0, R), sg), 2e-3);
    checkClose(r);
  }
  // The reference, too, takes the d2 = 0 branch here (so the comparison above is of the same case).
  const glm::dvec3 ref = shadeReferencePixel(g, single(l), 0, 0, {}).rgb;
  CHECK(pixelRel(glm::dvec4(ref, 1.0), glm::dvec4(want, 1.0), 1e-30) <= 1e-9);
}

TEST_CASE("hard case 2: N.L tiny negative gives exactly 0 for Lambert and specular, > 0 with wrap", "[hard-case]") {
  PlaneSceneParams p;
  p.eye = {0.0, 0.0, 1.0};
  p.fov_deg = 5.0;
  p.material.specular_albedo = 200;
  p.material.smoothness = 40;
  const GBuffer base = makePlaneGBuffer(p);
  const glm::dvec3 P0 = pixelPositionWorld(base, 16, 12), N = decodeNormal(encodeNormal(p.plane_normal));
  // A distant light 0.06 degrees below the tangent plane of the decoded normal.
  const glm::dvec3 t = glm::normalize(glm::cross(N, glm::dvec3(0.0, 1.0, 0.0)));
  const Light l = makePointLight(P0 + 500.0 * glm::normalize(t - 1e-3 * N), {1, 1, 1}, 1e6, 1000.0);
  for (int y = 0; y < base.height; ++y)
    for (int x = 0; x < base.width; ++x) {
      const glm::dvec3 L = glm::normalize(l.position - pixelPositionWorld(base, x, y));
      REQUIRE(glm::dot(N, L) < -1e-4);  // every pixel of the patch is just below the horizon
      REQUIRE(glm::dot(N, L) > -2e-3);
    }
  SECTION("standard: exactly zero") {
    for (const bool sg : {false, true}) {
      const Rendered r = renderBoth(base, single(l), sg);
      for (size_t i = 0; i < r.uber.rgba.size(); i += 4) {
        CHECK(r.uber.rgba[i] == 0);
        CHECK(r.uber.rgba[i + 3] == 0x3C00);
      }
      CHECK(differingPixels(r.uber, r.ref) == 0);
    }
  }
  for (const uint8_t id : {2, 3, 4}) {  // skin wrap, translucent, foliage: lit from just below
    DYNAMIC_SECTION("back-lit material " << int(id)) {
      PlaneSceneParams q = p;
      q.material.material_id = id;
      q.material.material_param = 255;
      const GBuffer g = makePlaneGBuffer(q);
      const Rendered r = renderBoth(g, single(l));
      checkClose(r);
      CHECK(pixel(r.uber, 16, 12).r > 0.0);  // foliage transmits m * 1e-3: small but not zero
      RenderOptions none;
      none.cull = CullMode::None;
      CHECK(differingPixels(r.uber, renderUber(g, single(l), none)) == 0);  // no cone culling of back-lit pixels
    }
  }
}

TEST_CASE("hard case 3: L = -V has no half vector: specular 0, back-lit diffuse kept, no NaN", "[hard-case]") {
  SurfaceSample s;
  s.normal = {128, 128, 255};
  s.albedo = {230, 180, 120};
  s.specular_albedo = 255;
  s.smoothness = 200;
  s.material_id = TS_MATERIAL_TRANSLUCENT;
  s.material_param = 255;
  const GBuffer g = orthoPixel(s);
  const glm::dvec3 P = pixelPositionWorld(g, 0, 0);
  const double R = 5.0;
  const Light l = makePointLight(P - 2.0 * kV, {1, 1, 1}, 3.0, R);  // directly behind the point
  const glm::dvec3 N = decodeNormal(s.normal);
  const double y = std::fmin(std::fmax(1.0 - 0.2 * glm::dot(kV, N), 0.0), 1.0);
  const glm::dvec3 want = decodeAlbedo(s.albedo) * 3.0 * att(4.0, R) * (std::pow(y, 4.0) + 0.05) * 1.0;
  for (const bool sg : {false, true}) {
    const Rendered r = renderBoth(g, single(l), sg);
    checkPixelNear(pixel(r.uber, 0, 0), want, 2e-3);
    checkClose(r);
  }
}

TEST_CASE("hard case 4: n = 2048 at the mirror direction with huge intensity clamps to 65504, never Inf", "[hard-case]") {
  SurfaceSample s;
  s.normal = {128, 128, 255};
  s.smoothness = 255;
  s.specular_albedo = 255;
  const GBuffer g = orthoPixel(s);
  const glm::dvec3 N = decodeNormal(s.normal);
  const Light l = makePointLight(pixelPositionWorld(g, 0, 0) + 2.0 * reflectV(N, kV), {1, 1, 1}, 1e6, 10.0);
  for (const bool sg : {false, true}) {
    const Rendered r = renderBoth(g, single(l), sg);
    for (int c = 0; c < 3; ++c) CHECK(r.uber.rgba[size_t(c)] == 0x7BFFu);  // 65504
    CHECK(differingPixels(r.uber, r.ref) == 0);
  }
  // A whole plane of sharp highlights: saturated pixels are 65504, none Inf.
  PlaneSceneParams p;
  p.material = s;
  p.material.material_id = TS_MATERIAL_METALLIC;
  p.material.albedo = {255, 255, 255};
  const GBuffer plane = makePlaneGBuffer(p);
  const Rendered r = renderBoth(plane, single(makePointLight({0.0, 0.0, 1.0}, {1, 1, 1}, 1e8, 20.0)));
  int saturated = 0;
  for (uint16_t w : r.uber.rgba) saturated += w == 0x7BFFu;
  CHECK(saturated > 0);
  CHECK(differingPixels(r.uber, r.ref) == 0);
}

TEST_CASE("hard case 5 and 19: N.H > 1 from an unnormalised 8-bit normal; n = 2048 peak within 1e-3", "[hard-case]") {
  SurfaceSample s;
  s.normal = {200, 60, 230};  // decodes to length 1.118: without renormalising N.H would reach 1.118
  s.smoothness = 255;
  s.specular_albedo = 255;
  s.albedo = {0, 0, 0};
  const GBuffer g = orthoPixel(s);
  const glm::dvec3 N = decodeNormal(s.normal), L = reflectV(N, kV);
  const double R = 4.0, C = 2.0;
  const Light l = makePointLight(pixelPositionWorld(g, 0, 0) + 1.5 * L, {1, 1, 1}, C, R);
  // At the mirror direction x = 1: D = 1, F = 1, so spec = 257 (N.L) C att exactly.
  const double want = 257.0 * glm::dot(N, L) * C * att(2.25, R);
  REQUIRE(want > 100.0);
  REQUIRE(want < 60000.0);
  const Rendered r = renderBoth(g, single(l));
  checkPixelNear(pixel(r.uber, 0, 0), glm::dvec3(want), 1e-3);
  const glm::dvec3 ref = shadeReferencePixel(g, single(l), 0, 0, {}).rgb;
  CHECK(std::fabs(ref.x - want) <= 1e-9 * want);
}

TEST_CASE("hard case 19: n = 2048 highlight peak in perspective is within 1e-3 of the double reference", "[hard-case]") {
  PlaneSceneParams p;
  p.material.smoothness = 255;
  p.material.specular_albedo = 255;
  p.material.albedo = {40, 40, 40};
  const GBuffer g = makePlaneGBuffer(p);
  for (const auto& [x, y] : {std::pair{16, 12}, std::pair{3, 20}, std::pair{29, 2}}) {
    const glm::dvec3 P = pixelPositionWorld(g, x, y), N = decodeNormal(encodeNormal(p.plane_normal));
    const glm::dvec3 V = glm::normalize(p.eye - P);
    const LightList l = single(makePointLight(P + 1.5 * reflectV(N, V), {1.0, 0.9, 0.8}, 3.0, 5.0));
    const glm::dvec3 ref = shadeReferencePixel(g, l, x, y, {}).rgb;
    const glm::dvec4 got = pixel(renderUber(g, l), x, y);
    INFO("pixel " << x << ", " << y << ": got " << got.r << ", reference " << ref.r);
    REQUIRE(ref.r > 100.0);
    CHECK(pixelRel(got, glm::dvec4(ref, 1.0)) <= 1e-3);
  }
}

TEST_CASE("hard case 6: degenerate 8-bit normal bytes normalise robustly and match the reference", "[hard-case]") {
  const glm::u8vec3 normals[] = {{127, 128, 127}, {128, 128, 128}, {127, 127, 127}, {128, 127, 128},
                                 {0, 0, 0},       {255, 255, 255}, {127, 128, 255}, {128, 0, 128}};
  PlaneSceneParams p;
  p.keep_material_normal = true;
  GBuffer g = makePlaneGBuffer(p);
  fillGBuffer(&g, [&](int x, int y, const Ray& ray) {
    SurfaceSample s;
    s.position = *intersectPlane(ray, p.plane_point, p.plane_normal);
    s.normal = normals[size_t(x + y) % 8];
    s.specular_albedo = 60;
    s.smoothness = 90;
    return s;
  });
  const glm::dvec3 P = pixelPositionWorld(g, 16, 12);  // (16 + 12) % 8 = 4: bytes (0, 0, 0)
  const glm::dvec3 N = glm::normalize(glm::dvec3(-1.0, -1.0, -1.0));
  const Light l = makePointLight(P + N, {1, 1, 1}, 2.0, 3.0);
  for (const bool sg : {false, true}) checkClose(renderBoth(g, single(l), sg));
  // (127, 128, 127) decodes to (-1, 1, -1)/255: its direction (-1, 1, -1)/sqrt(3), never the fallback.
  SurfaceSample s;
  s.normal = {127, 128, 127};
  const GBuffer one = orthoPixel(s);
  const glm::dvec3 Nd = glm::normalize(glm::dvec3(-1.0, 1.0, -1.0));
  const Light lo = makePointLight(pixelPositionWorld(one, 0, 0) + Nd, {1, 1, 1}, 2.0, 3.0);
  checkPixelNear(pixel(renderUber(one, single(lo)), 0, 0), glm::dvec3(2.0 * att(1.0, 3.0)), 1e-3);
}

TEST_CASE("hard case 7: smoothness 0 and 255 give n = 2 and n = 2048, finite and as the closed form", "[hard-case]") {
  PlaneSceneParams p;
  p.keep_material_normal = true;
  GBuffer g = makePlaneGBuffer(p);
  fillGBuffer(&g, [&](int x, int, const Ray& ray) {
    SurfaceSample s;
    s.position = *intersectPlane(ray, p.plane_point, p.plane_normal);
    s.smoothness = x < 16 ? 0 : 255;
    s.specular_albedo = 200;
    s.albedo = {90, 120, 150};
    return s;
  });
  const LightList l = single(makePointLight({0.3, 0.2, 1.0}, {1, 1, 1}, 4.0, 6.0));
  for (const bool sg : {false, true}) checkClose(renderBoth(g, l, sg));
  for (const uint8_t sm : {uint8_t(0), uint8_t(255)}) {
    SurfaceSample s;
    s.smoothness = sm;
    s.specular_albedo = 200;
    const GBuffer one = orthoPixel(s);
    const glm::dvec3 Ldir = glm::normalize(glm::dvec3(0.2, -0.1, 1.0)), N = decodeNormal(s.normal);
    const LightList lo = single(makePointLight(pixelPositionWorld(one, 0, 0) + Ldir, {1, 1, 1}, 4.0, 6.0));
    for (const bool sg : {false, true})
      checkPixelNear(pixel(renderUber(one, lo, sg ? sgOptions() : RenderOptions{}), 0, 0),
                     standardClosedForm(s, N, kV, Ldir, glm::dvec3(4.0 * att(1.0, 6.0)), sg), 2e-3);
  }
}

TEST_CASE("hard case 8: N.H = 0 (pow(0, n)) and translucency power edges are finite and exact", "[hard-case]") {
  SurfaceSample s;
  s.normal = {230, 128, 60};  // faces away from the eye (N.V < 0), as a normal map can
  s.specular_albedo = 255;
  s.albedo = {200, 200, 200};
  const glm::dvec3 N = decodeNormal(s.normal);
  REQUIRE(glm::dot(N, kV) < 0.0);
  const glm::dvec3 L = kV - 2.0 * glm::dot(N, kV) * N;  // N.(L + V) = 0: the half vector is tangent
  for (const uint8_t sm : {uint8_t(0), uint8_t(255)})
    for (const uint8_t id : {uint8_t(TS_MATERIAL_STANDARD), uint8_t(TS_MATERIAL_TRANSLUCENT)}) {
      DYNAMIC_SECTION("smoothness " << int(sm) << " material " << int(id)) {
        s.smoothness = sm;
        s.material_id = id;
        s.material_param = 0;  // translucency weight 0: the y^4 term must vanish, not turn NaN
        const GBuffer g = orthoPixel(s);
        const LightList l = single(makePointLight(pixelPositionWorld(g, 0, 0) + 1.5 * L, {1, 1, 1}, 3.0, 4.0));
        for (const bool sg : {false, true}) {
          const Rendered r = renderBoth(g, l, sg);
          checkPixelNear(pixel(r.uber, 0, 0), standardClosedForm(s, N, kV, L, glm::dvec3(3.0 * att(2.25, 4.0)), sg), 2e-3);
          checkClose(r);
        }
      }
    }
}

namespace {

/// Hard case 11's frame: a highlight tail, a radiance and an attenuation in the float denormal range.
GBuffer denormalCaseGBuffer(LightList* out) {
  PlaneSceneParams p;
  p.width = 64;
  p.height = 48;
  p.material.smoothness = 255;
  p.material.specular_albedo = 255;
  p.material.albedo = {0, 0, 0};
  const GBuffer g = makePlaneGBuffer(p);
  const glm::dvec3 P = pixelPositionWorld(g, 32, 24), N = decodeNormal(encodeNormal(p.plane_normal));
  LightList l;
  // An n = 2048 highlight whose tail crosses the float denormal range (x in [0.9496, 0.957]).
  l.lights.push_back(makePointLight(P + 2.0 * reflectV(N, glm::normalize(p.eye - P)), {1, 1, 1}, 0.5, 30.0));
  // A radiance in the float denormal range, and a light whose radius ends just beyond the plane.
  l.lights.push_back(makePointLight({0.0, 0.0, 1.0}, {1e-39, 1e-39, 1e-39}, 1.0, 10.0));
  l.lights.push_back(makePointLight({-1.0, 0.5, 3.0}, {1, 1, 1}, 1e-30, 3.0001));
  *out = l;
  return g;
}

}  // namespace

TEST_CASE("hard case 11: denormal-range lobes and attenuations flush to zero and match the reference", "[hard-case]") {
  LightList l;
  const GBuffer g = denormalCaseGBuffer(&l);
  const Rendered r = renderBoth(g, l);
  checkClose(r);
  int64_t tail = 0, mismatched = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const glm::dvec4 ref = pixel(r.ref, x, y), got = pixel(r.uber, x, y);
      if (std::fmax(ref.r, std::fmax(ref.g, ref.b)) >= kCompareFloor) continue;
      ++tail;
      for (int c = 0; c < 3; ++c) mismatched += std::fabs(got[c] - ref[c]) > 1e-6;
    }
  INFO(tail << " pixels below the floor");
  CHECK(tail > 100);
  CHECK(mismatched == 0);
}

TEST_CASE("hard case 11 renders the same bits and counts whatever the calling thread's MXCSR, on it as on a worker thread, and the caller gets its own MXCSR back", "[hard-case]") {
  LightList l;
  const GBuffer g = denormalCaseGBuffer(&l);
  // The caller computes with denormals (FTZ and DAZ off) and rounds toward zero: the kernels on
  // its thread must still run in their own mode, and give the caller its mode back.
  const unsigned callers = (_mm_getcsr() & ~kMxcsrFlushDenormals) | kMxcsrRoundTowardZero;
  RenderOptions caller, helper;
  caller.workers = helper.workers = 1;
  helper.caller_renders = false;  // the one worker is a thread of its own, in the kernels' mode
  FrameStats cs, hs;
  HdrImage a;
  unsigned after = 0;
  {
    const ScopedMxcsr mode(callers);
    a = renderUber(g, l, caller, &cs);
    after = _mm_getcsr();
  }
  const HdrImage b = renderUber(g, l, helper, &hs), c = renderUber(g, l, caller);  // c: in the default mode
  CHECK((after & ~0x3Fu) == (callers & ~0x3Fu));  // the control bits (not the sticky exception flags)
  CHECK(differingPixels(a, b) == 0);
  CHECK(differingPixels(a, c) == 0);
  CHECK(cs.lit_light_pixels == hs.lit_light_pixels);
  CHECK(cs.light_quads_att_skipped == hs.light_quads_att_skipped);
  CHECK(cs.light_quads_specular == hs.light_quads_specular);
  CHECK(cs.light_quads_lobe_skipped == hs.light_quads_lobe_skipped);
}
