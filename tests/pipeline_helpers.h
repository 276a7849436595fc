// tests/pipeline_helpers.h — shared helpers of the pipeline_tests: render uber / reference, compare.
#pragma once
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/frame_renderer.h"
#include "reference/reference_shader.h"
#include "scene/default_scene.h"
#include "scene/hdr_image.h"
#include "scene/image_compare.h"
#include "tests/support/synthetic_scene.h"

namespace tileshade::pipeline {

/// The default scene at a size, generated once per process.
inline const Scene& defaultScene(int width, int height) {
  static std::map<std::pair<int, int>, std::unique_ptr<Scene>> cache;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{width, height}];
  if (!slot) {
    DefaultSceneParams p;
    p.width = width;
    p.height = height;
    slot = std::make_unique<Scene>(makeDefaultScene(p));
  }
  return *slot;
}

/// The catalog of the key set the tileshade executable embeds (permutations/default_scene_keys.txt
/// plus the übershaders), built once per process through the content cache.
std::shared_ptr<const Catalog> embeddedKeySetCatalog();

/// Renders with the tile pipeline (fails the test when the renderer cannot be made or render
/// fails). In uber mode the same frame is also rendered in perm mode with the embedded key set,
/// and the two must agree bit for bit: every pipeline test is a perm-parity test as well.
inline HdrImage renderUber(const GBuffer& g, const LightList& lights, const RenderOptions& options = {},
                           FrameStats* stats = nullptr) {
  std::string err;
  std::unique_ptr<FrameRenderer> r = FrameRenderer::create(options, &err);
  INFO(err);
  REQUIRE(r != nullptr);
  HdrImage out;
  FrameStats local;
  REQUIRE(r->render(g, lights, &out, stats ? stats : &local, &err));
  if (options.mode == RenderMode::Uber && options.cull != CullMode::None && g.pixelCount() <= 256 * 256) {
    // Small frames (every hard case): --validate-culling must find no culled light that
    // contributes, and recording must not change a bit.
    FrameRecorder::Options ro;
    ro.validate_culling = true;
    ro.pixel_lights = true;
    FrameRecorder recorder(ro);
    RenderOptions vo = options;
    vo.recorder = &recorder;
    std::unique_ptr<FrameRenderer> vr = FrameRenderer::create(vo, &err);
    REQUIRE(vr != nullptr);
    HdrImage validated;
    FrameStats vs;
    REQUIRE(vr->render(g, lights, &validated, &vs, &err));
    const std::vector<CullingError> errors = recorder.cullingErrors();
    INFO("culling errors " << recorder.cullingErrorTotal() << (errors.empty() ? std::string() :
         ", first: tile " + std::to_string(errors[0].tile) + " subtile " + std::to_string(errors[0].subtile) + " light " +
         std::to_string(errors[0].light) + " stage " + cullStageName(errors[0].stage)));
    CHECK(recorder.cullingErrorTotal() == 0);
    CHECK(validated.rgba == out.rgba);
  }
  if (options.mode == RenderMode::Uber) {
    RenderOptions po = options;
    po.mode = RenderMode::Perm;
    po.catalog = embeddedKeySetCatalog();
    std::unique_ptr<FrameRenderer> pr = FrameRenderer::create(po, &err);
    INFO(err);
    REQUIRE(pr != nullptr);
    HdrImage perm;
    FrameStats ps;
    REQUIRE(pr->render(g, lights, &perm, &ps, &err));
    size_t differing = 0;
    for (size_t i = 0; i < out.rgba.size(); ++i) differing += out.rgba[i] != perm.rgba[i];
    INFO("perm vs uber: exact " << ps.overlay.resolved_exact << ", superset " << ps.overlay.resolved_superset
                                << ", uber " << ps.overlay.resolved_uber);
    CHECK(differing == 0);
  }
  return out;
}

inline RenderOptions sgOptions(RenderOptions o = {}) {
  o.specular_sg = true;
  return o;
}

inline HdrImage renderRef(const GBuffer& g, const LightList& lights,
                          SpecularModel model = SpecularModel::Exact) {
  ReferenceOptions o;
  o.specular = model;
  HdrImage out;
  std::string err;
  INFO(err);
  REQUIRE(renderReference(g, lights, o, &out, nullptr, &err));
  return out;
}

inline FloatImage toFloat(const HdrImage& h) { return toFloatImage(h); }

inline CompareResult compare(const HdrImage& reference, const HdrImage& test) {
  CompareResult c;
  std::string err;
  INFO(err);
  REQUIRE(compareImages(toFloat(reference), toFloat(test), &c, &err));
  return c;
}

/// Pixels whose four fp16 words differ (bitwise).
inline int64_t differingPixels(const HdrImage& a, const HdrImage& b) {
  REQUIRE(a.rgba.size() == b.rgba.size());
  int64_t n = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4)
    n += a.rgba[i] != b.rgba[i] || a.rgba[i + 1] != b.rgba[i + 1] || a.rgba[i + 2] != b.rgba[i + 2] ||
         a.rgba[i + 3] != b.rgba[i + 3];
  return n;
}

/// The first differing pixel as "(x, y): a ... vs b ...", or "" when identical.
inline std::string firstDifference(const HdrImage& a, const HdrImage& b) {
  for (size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); i += 4)
    for (int c = 0; c < 4; ++c)
      if (a.rgba[i + c] != b.rgba[i + c]) {
        const size_t p = i / 4;
        std::string s = "(" + std::to_string(p % size_t(a.width)) + ", " + std::to_string(p / size_t(a.width)) + ")";
        for (const HdrImage* im : {&a, &b}) {
          s += " [";
          for (int k = 0; k < 4; ++k) s += std::to_string(halfToFloat(im->rgba[i + k])) + (k < 3 ? " " : "]");
        }
        return s;
      }
  return "";
}

/// Channel words that are fp16 NaN or Inf (exponent field all ones).
inline int64_t nonFiniteWords(const HdrImage& h) {
  int64_t n = 0;
  for (uint16_t w : h.rgba) n += (w & 0x7C00u) == 0x7C00u;
  return n;
}

/// Channel words with the sign bit set (the store rule never writes negatives, not even -0).
inline int64_t negativeWords(const HdrImage& h) {
  int64_t n = 0;
  for (uint16_t w : h.rgba) n += (w & 0x8000u) != 0;
  return n;
}

inline glm::dvec4 pixel(const HdrImage& h, int x, int y) {
  const size_t i = (size_t(y) * size_t(h.width) + size_t(x)) * 4;
  return {halfToFloat(h.rgba[i]), halfToFloat(h.rgba[i + 1]), halfToFloat(h.rgba[i + 2]), halfToFloat(h.rgba[i + 3])};
}

/// Worst per-channel relative error |t - r| / max(|r|, floor) over RGB at one pixel.
inline double pixelRel(const glm::dvec4& t, const glm::dvec4& r, double floor = kCompareFloor) {
  double worst = 0;
  for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(t[c] - r[c]) / std::fmax(std::fabs(r[c]), floor));
  return worst;
}

/// Uber and reference images of one frame, and their comparison (reference first).
struct Rendered {
  HdrImage uber, ref;
  CompareResult cmp;
};

/// Renders both, and checks the uber output is finite and non-negative (the store rule).
inline Rendered renderBoth(const GBuffer& g, const LightList& lights, bool sg = false, RenderOptions o = {}) {
  o.specular_sg = sg;
  Rendered r{renderUber(g, lights, o), renderRef(g, lights, sg ? SpecularModel::SphericalGaussian : SpecularModel::Exact), {}};
  r.cmp = compare(r.ref, r.uber);
  CHECK(nonFiniteWords(r.uber) == 0);
  CHECK(negativeWords(r.uber) == 0);
  return r;
}

/// The accuracy bar of the suite: p99 and max relative error over pixels above the floor.
inline void checkClose(const Rendered& r, double p99 = 1e-3, double max = 4e-3) {
  INFO("p99 rel " << r.cmp.p99_rel << ", max rel " << r.cmp.max_rel << ", max abs " << r.cmp.max_abs
                  << ", pixels above floor " << r.cmp.pixels_above_floor);
  CHECK(r.cmp.p99_rel <= p99);
  CHECK(r.cmp.max_rel <= max);
}

/// A 1x1 orthographic frame whose one pixel reconstructs exactly in float and double alike:
/// the eye at the origin, x_ndc = y_ndc = 0, depth24 = 2^23, z_rel = -8 z_ndc, so P = (0, 0, ~-4)
/// and V = (0, 0, 1) exactly. Lets a test put a light exactly at, or exactly behind, the point.
inline GBuffer orthoPixel(const test::SurfaceSample& s) {
  Camera cam;
  glm::dmat4 m(0.0);
  m[0][0] = 0.5;
  m[1][1] = 0.5;
  m[2][2] = -0.125;
  m[3][3] = 1.0;
  cam.world_to_ndc = m;
  GBuffer g = test::makeGBuffer(1, 1, cam);
  test::writePixel(&g, 0, 0, s);
  g.z[0] = test::packZ(1u << 23, s.stencil);
  return g;
}

}  // namespace tileshade::pipeline
