// tests/test_api_approximations.cpp — the public renderer's measured approximations (attenuation
// cut-off, normal-cone threshold): they reach the tile pipeline as the error report applies them,
// they keep permutations equal to the übershader, and bad values are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"
#include "tests/support/public_views.h"
#include "tests/support/render_frame.h"
#include "tileshade/tileshade.h"

namespace api = tileshade::api;
using tileshade::test::publicLights;
using tileshade::test::publicView;

namespace {

const tileshade::Scene& smallScene() {
  static const tileshade::Scene scene = tileshade::makeDefaultScene({640, 360, 1024, 1});  // large enough for cone culls
  return scene;
}

std::vector<uint16_t> renderApi(const api::RendererOptions& o) {
  std::string err;
  auto r = api::Renderer::create(o, api::Catalog::embedded(), &err);
  INFO(err);
  REQUIRE(r);
  const tileshade::Scene& s = smallScene();
  std::vector<uint16_t> pixels(s.gbuffer.pixelCount() * 4, 0xABCD);
  REQUIRE(r->render(publicView(s.gbuffer), publicLights(s.lights), {pixels.data(), s.gbuffer.width, s.gbuffer.height, 0},
                    nullptr, &err));
  return pixels;
}

/// The same frame through the runtime with the approximations set as the error report sets them.
std::vector<uint16_t> renderRuntime(double cutoff, double cone) {
  tileshade::RenderOptions o;
  o.mode = tileshade::RenderMode::Uber;
  o.workers = 2;
  o.attenuation_cutoff = cutoff;
  o.normal_cone_max_nl = cone;
  return tileshade::test::renderFrame(smallScene(), o).image.rgba;
}

}  // namespace

TEST_CASE("api: attenuation_cutoff and normal_cone_max_nl give the runtime's bits for the same settings, from both kernel modes", "[api]") {
  const std::vector<uint16_t> exact = renderRuntime(0.0, 0.0);
  for (const auto& [cutoff, cone] : std::vector<std::pair<double, double>>{{0.03, 0.0}, {0.0, 0.5}, {0.01, 0.2}}) {
    INFO("cutoff " << cutoff << ", cone " << cone);
    const std::vector<uint16_t> expected = renderRuntime(cutoff, cone);
    CHECK(expected != exact);  // each setting changes this scene, so ignoring it would be caught
    for (api::KernelMode mode : {api::KernelMode::Ubershader, api::KernelMode::Permutations}) {
      api::RendererOptions o;
      o.kernels = mode;
      o.workers = 2;
      o.attenuation_cutoff = cutoff;
      o.normal_cone_max_nl = cone;
      CHECK(renderApi(o) == expected);
    }
  }
}

TEST_CASE("api: an approximation out of its range, or asked of the Reference, is refused with its name", "[api]") {
  struct Bad {
    api::KernelMode mode;
    double cutoff, cone;
    const char* phrase;
  };
  for (const Bad& b : {Bad{api::KernelMode::Ubershader, -0.1, 0.0, "attenuation_cutoff must be in [0, 1]"},
                       Bad{api::KernelMode::Ubershader, 1.5, 0.0, "attenuation_cutoff must be in [0, 1]"},
                       Bad{api::KernelMode::Permutations, 0.0, 1.0, "normal_cone_max_nl must be in [0, 1)"},
                       Bad{api::KernelMode::Permutations, 0.0, std::nan(""), "normal_cone_max_nl must be in [0, 1)"},
                       Bad{api::KernelMode::Reference, 0.01, 0.0, "the reference stays exact"}}) {
    api::RendererOptions o;
    o.kernels = b.mode;
    o.attenuation_cutoff = b.cutoff;
    o.normal_cone_max_nl = b.cone;
    std::string err;
    CHECK_FALSE(api::Renderer::create(o, api::Catalog::embedded(), &err));
    CHECK(err.find(b.phrase) != std::string::npos);
  }
}
