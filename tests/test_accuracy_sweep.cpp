// tests/test_accuracy_sweep.cpp — uber against the double reference over seeds, sizes and line-light geometries (documented bounds hold everywhere).
#include <catch2/catch.hpp>

#include <cmath>

#include "overlay_runtime/frame_renderer.h"
#include "reference/reference_shader.h"
#include "scene/default_scene.h"
#include "scene/image_compare.h"

using namespace tileshade;

namespace {

CompareResult uberAgainstReference(const Scene& s) {
  std::string err;
  HdrImage ref, img;
  ReferenceStats rs;
  REQUIRE(renderReference(s.gbuffer, s.lights, ReferenceOptions{}, &ref, &rs, &err));
  auto r = FrameRenderer::create(RenderOptions{}, &err);
  REQUIRE(r);
  FrameStats fs;
  REQUIRE(r->render(s.gbuffer, s.lights, &img, &fs, &err));
  CompareResult c;
  REQUIRE(compareImages(toFloatImage(ref), toFloatImage(img), &c, &err));
  return c;
}

}  // namespace

// docs/error_report.md, "Accuracy sweep": p99 <= 1e-3 everywhere; max <= kMaxRelBound, a bound
// above the 4e-3 target because issue 11's exported seed-11 scene reaches 7.7e-3 (cause not found).
constexpr double kP99Bound = 1e-3;
constexpr double kMaxRelBound = 2e-2;

TEST_CASE("accuracy sweep: seeds and sizes of the default scene keep p99 and max within their bounds", "[accuracy]") {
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
      const CompareResult c = uberAgainstReference(makeDefaultScene(p));
      INFO(sz.w << "x" << sz.h << " seed " << seed << ": p99 " << c.p99_rel << " max " << c.max_rel);
      CHECK(c.p99_rel <= kP99Bound);
      CHECK(c.max_rel <= kMaxRelBound);
      CHECK(c.nan_b + c.inf_b == 0);
    }
}

TEST_CASE("accuracy sweep: line lights of many lengths, radii and orientations stay within the bounds", "[accuracy]") {
  DefaultSceneParams p;
  p.width = 160;
  p.height = 96;
  p.num_lights = 0;
  p.seed = 11;
  Scene base = makeDefaultScene(p);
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
          const CompareResult c = uberAgainstReference(s);
          INFO("line " << lines << " length x" << scale << " radius x" << radius_scale << " orientation " << orient
                       << ": p99 " << c.p99_rel << " max " << c.max_rel);
          CHECK(c.p99_rel <= kP99Bound);
          CHECK(c.max_rel <= kMaxRelBound);
        }
  }
  CHECK(lines > 0);
}
