// tests/test_report_settings.cpp — the mechanisms behind two kinds of error-report setting: the
// math tiers are kernels of their own, and the attenuation cut-off radius is where its fraction says.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/kernel_resolver.h"
#include "permutations/kernel_isa.h"
#include "tests/support/render_frame.h"
#include "tests/support/report_scene.h"

using namespace tileshade;

TEST_CASE("math tiers are separate kernels: rsqrt 2 or 1 steps and fast exp2/log2 change the image, 3 steps and the pre-section-18 exp2/log2 agree within fp16", "[error-report]") {
  const Scene scene = test::smallReportScene();
  const FloatImage shipping = test::renderToFloat(scene, RenderOptions{});
  for (KernelMath m : {KernelMath::Rsqrt3, KernelMath::Rsqrt2, KernelMath::Rsqrt1, KernelMath::FastExpLog,
                       KernelMath::PrevExpLog}) {
    RenderOptions o;
    o.kernel_math = m;
    const FloatImage img = test::renderToFloat(scene, o);
    INFO("tier " << int(m));
    const ts_KernelEntry tier = uberKernel(bestCpuIsa(), false, m);
    CHECK(tier != nullptr);
    CHECK(tier != uberKernel(bestCpuIsa(), false, KernelMath::Shipping));
    if (m == KernelMath::Rsqrt3 || m == KernelMath::PrevExpLog) {
      // 3 Newton steps (1.9 ULP) and sqrt + divide (1.5 ULP), and the previous exp2/log2 and the
      // present ones (both ~1e-7), are closer than fp16 resolves: the two images agree within one
      // fp16 step (not necessarily bit for bit).
      REQUIRE(img.rgba.size() == shipping.rgba.size());
      for (size_t i = 0; i < img.rgba.size(); ++i)
        REQUIRE(std::fabs(img.rgba[i] - shipping.rgba[i]) <= std::ldexp(std::fabs(shipping.rgba[i]), -10) + 1e-7f);
    } else {
      CHECK(img.rgba != shipping.rgba);
    }
    RenderOptions perm = o;
    perm.mode = RenderMode::Perm;
    std::string err;
    CHECK(FrameRenderer::create(perm, &err) == nullptr);  // übershader only: refused, not silently shipping
    CHECK(err.find("übershader") != std::string::npos);
  }
}

TEST_CASE("attenuation cut-off radius: att(R') is the cut-off fraction of att(R/2), 0 gives R", "[error-report]") {
  for (double R : {0.5, 2.0, 10.0})
    for (double c : {1e-3, 1e-2, 0.1}) {
      const double Rc = attenuationCutoffRadius(R, c);
      const double att_at = 1.0 / (0.01 + Rc * Rc) - 1.0 / (0.01 + R * R);
      const double at_half = 1.0 / (0.01 + R * R / 4.0) - 1.0 / (0.01 + R * R);
      CHECK(att_at == Approx(c * at_half).epsilon(1e-9));
      CHECK(Rc < R);
    }
  CHECK(attenuationCutoffRadius(3.0, 0.0) == 3.0);
}
