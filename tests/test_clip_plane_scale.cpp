// tests/test_clip_plane_scale.cpp — clip planes of any scale classify points like the file says:
// a valid plane whose normal is tiny (here 1e-200) must not remove its light.
#include <catch2/catch.hpp>

#include "tests/pipeline_helpers.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::pipeline;
using namespace tileshade::test;

TEST_CASE("clip planes with tiny or huge normals shade like the reference", "[hard-case]") {
  PlaneSceneParams p;
  p.width = 64;
  p.height = 48;
  p.material.albedo = {180, 150, 120};
  p.material.specular_albedo = 90;
  p.material.smoothness = 150;
  const GBuffer g = makePlaneGBuffer(p);
  for (double scale : {1e-200, 1e-30, 1.0, 1e8}) {
    DYNAMIC_SECTION("normal scale " << scale) {
      LightList l;
      for (int i = 0; i < 4; ++i) {
        Light light = makePointLight({-1.5 + i, 0.2, 0.6}, {1, 0.8, 0.6}, 2.0, 3.0);
        // x >= -0.25 (scaled): cuts the lit area, keeps the light where x is large enough.
        light.num_clip_planes = 1;
        light.clip_planes[0] = glm::dvec4(scale, 0.0, 0.0, 0.25 * scale);
        l.lights.push_back(light);
      }
      const Rendered r = renderBoth(g, l);
      checkClose(r);
      CHECK(r.cmp.pixels_above_floor > 100);  // the lights really reach the plane
    }
  }
}
