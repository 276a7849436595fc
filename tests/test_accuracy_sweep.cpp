// tests/test_accuracy_sweep.cpp — uber against the double reference over seeds, sizes, line-light geometries and the export-file round trip (documented bounds hold everywhere).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "overlay_runtime/frame_renderer.h"
#include "reference/reference_shader.h"
#include "reference/rounding_bound.h"
#include "scene/default_scene.h"
#include "scene/image_compare.h"
#include "tests/support/test_paths.h"

using namespace tileshade;

namespace {

// docs/error_report.md, "Accuracy sweep": p99 <= 1e-3 everywhere; every channel within the 4e-3
// target, or (a "conditioned" pixel: a light a few cm from the surface at grazing incidence) within
// the target plus the light-vector rounding bound of reference/rounding_bound.h.
constexpr double kP99Bound = 1e-3;
constexpr double kMaxRelTarget = 4e-3;
constexpr double kConditionedFraction = 1e-3;  // of the compared pixels

struct Measured {
  CompareResult compare;
  RoundingBoundCheck bound;
};

Measured uberAgainstReference(const Scene& s) {
  std::string err;
  HdrImage ref, img;
  ReferenceStats rs;
  REQUIRE(renderReference(s.gbuffer, s.lights, ReferenceOptions{}, &ref, &rs, &err));
  auto r = FrameRenderer::create(RenderOptions{}, &err);
  REQUIRE(r);
  FrameStats fs;
  REQUIRE(r->render(s.gbuffer, s.lights, &img, &fs, &err));
  Measured m;
  REQUIRE(compareImages(toFloatImage(ref), toFloatImage(img), &m.compare, &err));
  REQUIRE(checkRoundingBound(s.gbuffer, s.lights, ref, img, kMaxRelTarget, ReferenceOptions{}, &m.bound, &err));
  return m;
}

void checkBounds(const Measured& m) {
  INFO("p99 " << m.compare.p99_rel << " max " << m.compare.max_rel << "; " << m.bound.conditioned << " of "
              << m.bound.pixels << " pixels beyond " << kMaxRelTarget << ", " << m.bound.beyond_bound
              << " beyond their rounding bound (worst (" << m.bound.worst_x << ", " << m.bound.worst_y << ") at "
              << m.bound.worst_ratio << " of it)");
  CHECK(m.compare.p99_rel <= kP99Bound);
  CHECK(m.bound.beyond_bound == 0);
  CHECK(double(m.bound.conditioned) <= kConditionedFraction * double(m.bound.pixels));
  CHECK(m.compare.nan_b + m.compare.inf_b == 0);
}

// The scene as `export-scene` writes it and `render --gbuffer --lights` reads it back: the EXR
// stores the camera matrices in float, which moves far pixels by up to a depth step.
Scene throughFiles(const Scene& s, const std::string& name) {
  const std::string dir = test::scratchDir(name);
  std::string err;
  Scene back;
  REQUIRE(writeGBufferExr(dir + "/gbuffer.exr", s.gbuffer, &err));
  REQUIRE(writeLightsJson(dir + "/lights.json", s.lights, &err));
  REQUIRE(readGBufferExr(dir + "/gbuffer.exr", &back.gbuffer, &err));
  REQUIRE(readLightsJson(dir + "/lights.json", &back.lights, &err));
  return back;
}

}  // namespace

TEST_CASE("accuracy sweep: seeds and sizes of the default scene, in memory and through its files, keep the bounds", "[accuracy]") {
  struct Size {
    int w, h;
  };
  for (const Size sz : {Size{160, 96}, Size{96, 160}})
    for (uint64_t seed : {1u, 5u, 11u, 17u}) {
      DefaultSceneParams p;
      p.width = sz.w;
      p.height = sz.h;
      p.num_lights = 160;
      p.seed = seed;
      const Scene s = makeDefaultScene(p);
      for (bool files : {false, true}) {
        INFO(sz.w << "x" << sz.h << " seed " << seed << (files ? " through files" : " in memory"));
        checkBounds(uberAgainstReference(files ? throughFiles(s, "accuracy_sweep") : s));
      }
    }
}

TEST_CASE("accuracy sweep: line lights of many lengths, radii and orientations stay within the bounds", "[accuracy]") {
  DefaultSceneParams p;
  p.width = 160;
  p.height = 96;
  p.num_lights = 0;
  p.seed = 11;
  const Scene base = throughFiles(makeDefaultScene(p), "accuracy_lines");
  DefaultSceneParams lit = p;
  lit.num_lights = 256;
  const Scene with_lights = makeDefaultScene(lit);
  int lines = 0;
  for (const Light& l : with_lights.lights.lights) {
    if (l.type != LightType::Line) continue;
    if (++lines > 4) break;
    for (double scale : {0.05, 1.0, 2.5})
      for (double radius_scale : {0.5, 2.0})
        for (int orient = 0; orient < 3; ++orient) {
          Scene s = base;
          Light m = l;
          glm::dvec3 axis = (l.end - l.position) * scale;
          if (orient == 1) axis = glm::dvec3(axis.z, axis.x, axis.y);
          if (orient == 2) axis = glm::dvec3(axis.y, axis.z, axis.x);
          m.end = m.position + axis;
          m.radius = l.radius * radius_scale;
          s.lights.lights = {m};
          INFO("line " << lines << " length x" << scale << " radius x" << radius_scale << " orientation " << orient);
          checkBounds(uberAgainstReference(s));
        }
  }
  CHECK(lines > 0);
}

TEST_CASE("accuracy: issue 11's exported seed-11 scene exceeds 4e-3 only within the light-vector rounding bound", "[accuracy]") {
  DefaultSceneParams p;
  p.width = 640;
  p.height = 360;
  p.seed = 11;
  const Scene s = throughFiles(makeDefaultScene(p), "accuracy_seed11");
  const Measured m = uberAgainstReference(s);
  checkBounds(m);
  // The pixel: line light 402 passes 5 cm from a surface 148 units away at N.L = 0.016,
  // so the kernel's float rounding of P - O (|P - O| = 131) moves N.L by ~2e-4 / 0.05.
  CHECK(m.compare.max_rel > kMaxRelTarget);
  CHECK(m.bound.conditioned >= 1);
  const glm::dvec3 b = lightVectorRoundingBound(s.gbuffer, s.lights, 343, 214, ReferenceOptions{});
  const ReferencePixel r = shadeReferencePixel(s.gbuffer, s.lights, 343, 214, ReferenceOptions{});
  INFO("bound " << b.x << " " << b.y << " " << b.z << " at reference " << r.rgb.x << " " << r.rgb.y << " " << r.rgb.z);
  CHECK(b.z > kMaxRelTarget * r.rgb.z);   // conditioned: the bound exceeds the target there
  CHECK(b.z < 0.1 * r.rgb.z);             // but stays a small fraction of the pixel
}

TEST_CASE("accuracy: the seed-11 line light 402 alone, every material id, exceeds 4e-3 only within the rounding bound", "[accuracy]") {
  DefaultSceneParams p;
  p.width = 640;
  p.height = 360;
  p.seed = 11;
  const Scene exported = throughFiles(makeDefaultScene(p), "accuracy_seed11_ids");
  REQUIRE(exported.lights.lights.size() > 402);
  REQUIRE(exported.lights.lights[402].type == LightType::Line);
  uint64_t conditioned = 0;
  for (uint32_t id = 0; id < 6; ++id) {
    Scene s = exported;
    s.lights.lights = {exported.lights.lights[402]};
    for (uint32_t& w : s.gbuffer.gb2) w = (w & 0x00FFFFFFu) | (id << 24);
    INFO("material id " << id);
    const Measured m = uberAgainstReference(s);
    checkBounds(m);
    conditioned += m.bound.conditioned;
  }
  CHECK(conditioned >= 1);  // the pixel is conditioned for some material
}
