// tests/test_uber_exactness.cpp — uber images are bit-identical across culling, passes, switches, ISAs, workers.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "overlay_runtime/optimisations.h"
#include "overlay_runtime/scoped_mxcsr.h"
#include "tests/pipeline_helpers.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::pipeline;
using namespace tileshade::test;

namespace {

constexpr int kW = 256, kH = 192;  // 4 x 3 tiles

// The adversarial scene: floor, back wall and a side wall with normal-mapped, mixed-material
// surfaces, patches of back-facing normals, stencil regions and sky above the wall; lights at
// tile corners, clip planes through subtiles, stencil masks, all three types, wide/degenerate spots.
Scene makeAdversarialScene() {
  const Camera cam = makePerspectiveCamera({0.3, 2.0, 8.0}, {0.0, 0.8, 0.0}, {0.0, 1.0, 0.0}, 60.0,
                                           double(kW) / kH, 0.1, 100.0);
  Scene sc;
  sc.gbuffer = makeGBuffer(kW, kH, cam, 0.25);
  struct Plane {
    glm::dvec3 p, n;
  };
  const Plane planes[] = {{{0, 0, 0}, {0, 1, 0}}, {{0, 0, -4}, {0, 0, 1}}, {{-5, 0, 0}, {1, 0, 0}}};
  fillGBuffer(&sc.gbuffer, [&](int x, int y, const Ray& ray) {
    SurfaceSample s;
    double best = 1e30;
    int hit = -1;
    for (int i = 0; i < 3; ++i) {
      const auto h = intersectPlane(ray, planes[i].p, planes[i].n);
      if (!h || h->y > 4.0 || h->x < -5.0 || h->z < -4.0) continue;
      const double t = glm::length(*h - ray.origin);
      if (t < best) best = t, hit = i, s.position = *h;
    }
    if (hit < 0 || best > 90.0) {
      s.sky = true;
      return s;
    }
    // Normal map: gentle bumps on the left half (usable normal cones, standard-like materials),
    // strong bumps and every material on the right; patches of normals flipped to face away.
    const bool calm = x < kW / 2;
    glm::dvec3 n = planes[hit].n;
    const glm::dvec3 t1 = std::fabs(n.y) > 0.5 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 t2 = glm::cross(n, t1);
    const double amp = calm ? 0.08 : 0.6;
    n += amp * std::sin((calm ? 0.2 : 0.9) * x + 0.3 * y) * t1 + amp * std::cos(0.7 * y - 0.2 * x) * t2;
    if ((x / 40 + y / 24) % 7 == 3) n = -n;  // opposing normals inside subtiles
    s.normal = encodeNormal(n);
    const int region = (x / 16 + 3 * (y / 16)) % 7;
    static constexpr uint8_t kCalmIds[7] = {0, 1, 5, 9, 0, 1, 0};
    s.material_id = calm ? kCalmIds[region] : uint8_t(region == 6 ? 9 : region);  // 0..5 and an unknown id
    s.material_param = uint8_t((x * 7 + y * 13) & 0xFF);
    s.smoothness = uint8_t((x / 8) % 3 == 0 ? 255 : (x / 8) % 3 == 1 ? 0 : (x * 5 + y) & 0xFF);
    s.specular_albedo = uint8_t((y / 32) % 3 == 0 ? 0 : 10 + (x & 0x7F));
    s.albedo = {uint8_t(60 + (x & 0x7F)), uint8_t(200 - (y & 0x3F)), uint8_t(90 + ((x ^ y) & 0x3F))};
    s.irradiance = {uint8_t(x & 0x1F), uint8_t(y & 0x1F), 8};
    s.stencil = uint8_t(((x / 24) ^ (y / 20)) & 3);
    return s;
  });
  const GBuffer& g = sc.gbuffer;
  std::vector<Light>& L = sc.lights.lights;
  // Large spheres centred near tile corners (pixel corners at multiples of 64), just off the surface.
  for (int ty = 1; ty < 3; ++ty)
    for (int tx = 1; tx < 4; ++tx) {
      const size_t i = g.index(tx * 64, ty * 64);
      if (g.z[i] >= kSkyThreshold) continue;
      const glm::dvec3 P = pixelPositionWorld(g, tx * 64, ty * 64);
      const glm::dvec3 toward = glm::normalize(cameraPosition(cam) - P);
      L.push_back(makePointLight(P + 0.05 * toward, {1.0, 0.8, 0.6}, 2.0, 2.5 + 0.5 * tx));
      // A sphere whose boundary only grazes the corner region.
      L.push_back(makePointLight(P + 1.999 * toward, {0.4, 0.6, 1.0}, 5.0, 2.0));
    }
  // Clip planes cutting through subtiles; stencil-masked and diffuse-only lights.
  Light clip = makePointLight({0.2, 1.0, -1.0}, {1.0, 1.0, 0.9}, 6.0, 6.0);
  clip.num_clip_planes = 2;
  clip.clip_planes[0] = {1.0, 0.0, 0.0, -0.13};   // x >= 0.13
  clip.clip_planes[1] = {0.3, 0.0, 1.0, 2.0};     // oblique
  L.push_back(clip);
  for (int m = 1; m <= 3; ++m) {
    Light st = makePointLight({-2.0 + m, 0.6, -2.0}, {0.3 * m, 1.0, 0.5}, 3.0, 4.0);
    st.stencil_mask = uint8_t(m);
    st.diffuse_only = m == 2;
    L.push_back(st);
  }
  // Spots: ordinary, wide (> 90 deg), 180 deg, inner > outer, and a clipped one.
  L.push_back(makeSpotLight({0, 3, 0}, {0, -1, -0.2}, 15, 30, {1, 1, 1}, 20, 8));
  L.push_back(makeSpotLight({-3, 1, -3}, {1, -0.3, 0.5}, 60, 120, {0.8, 0.2, 0.2}, 8, 5));
  L.push_back(makeSpotLight({3, 0.5, -3.5}, {0, 0, 1}, 170, 180, {0.2, 0.8, 0.2}, 5, 4));
  Light spot = makeSpotLight({1.5, 2.5, 1.0}, {0, -1, 0}, 40, 25, {0.5, 0.5, 1}, 12, 6);
  spot.num_clip_planes = 1;
  spot.clip_planes[0] = {0.0, 0.0, -1.0, 0.5};  // z <= 0.5
  L.push_back(spot);
  // Lines: long diagonal, vertical along the wall, zero-length, and stencil-masked.
  L.push_back(makeLineLight({-4, 0.3, -3.8}, {4, 0.3, -3.8}, {1, 0.6, 0.2}, 4, 1.5));
  L.push_back(makeLineLight({-4.9, 0.1, -1}, {-4.9, 3.5, -1}, {0.2, 0.6, 1}, 6, 2));
  L.push_back(makeLineLight({1, 0.2, 1}, {1, 0.2, 1}, {1, 1, 1}, 3, 1.5));
  Light line = makeLineLight({-2, 0.05, 2}, {2, 0.05, -2}, {0.7, 0.7, 0.7}, 5, 1);
  line.stencil_mask = 2;
  L.push_back(line);
  // Lights behind the floor and the wall: culled by normal cones, except where normals are flipped.
  for (int i = 0; i < 4; ++i) {
    L.push_back(makePointLight({-4.0 + 2.0 * i, -1.6, -1.0 + 0.5 * i}, {0.9, 0.9, 1.0}, 4.0, 3.2));
    L.push_back(makeSpotLight({-4.0 + 2.0 * i, 1.0, -6.0}, {0, 0, 1}, 30, 80, {1.0, 0.7, 0.4}, 4.0, 4.5));
  }
  // The camera inside a light, and many small lights so capacity 16 needs several passes per tile.
  L.push_back(makePointLight(cameraPosition(cam) + glm::dvec3(0.1, -0.1, 0.0), {0.1, 0.1, 0.1}, 1.0, 12.0));
  for (int i = 0; i < 90; ++i) {
    const double a = i * 2.399963, r = 0.3 + 0.045 * i;
    L.push_back(makePointLight({r * std::cos(a), 0.1 + 0.02 * (i % 7), -1.0 + r * std::sin(a) * 0.6},
                               {0.5 + 0.5 * std::sin(i), 0.6, 0.5 + 0.5 * std::cos(i)}, 1.5, 0.8 + 0.01 * i));
  }
  return sc;
}

const Scene& adversarialScene() {
  static const Scene s = makeAdversarialScene();
  return s;
}

struct Case {
  const char* name;
  const Scene* scene;
};

std::vector<Case> scenes() { return {{"default 640x360", &defaultScene(640, 360)}, {"adversarial", &adversarialScene()}}; }

// Renders `scene` with the baseline (default options) and `variant`, and requires identical bits.
void requireIdentical(const Scene& scene, const RenderOptions& base, const RenderOptions& variant,
                      FrameStats* base_stats = nullptr, FrameStats* variant_stats = nullptr) {
  const HdrImage a = renderUber(scene.gbuffer, scene.lights, base, base_stats);
  const HdrImage b = renderUber(scene.gbuffer, scene.lights, variant, variant_stats);
  INFO("first difference: " << firstDifference(a, b));
  CHECK(differingPixels(a, b) == 0);
}

FrameStats noneStats(const Scene& scene, bool sg) {
  RenderOptions o;
  o.cull = CullMode::None;
  o.specular_sg = sg;
  FrameStats st;
  renderUber(scene.gbuffer, scene.lights, o, &st);
  return st;
}

}  // namespace

TEST_CASE("uber adversarial scene is meaningful: lit, mixed, and within the reference", "[pipeline]") {
  const Scene& s = adversarialScene();
  FrameStats st;
  const HdrImage uber = renderUber(s.gbuffer, s.lights, {}, &st);
  CHECK(st.tiles_all_sky == 0);
  CHECK(st.subtiles_all_sky > 0);                 // sky above the wall
  CHECK(st.culled_by_clip_planes > 0);
  CHECK(st.culled_by_stencil > 0);
  CHECK(st.culled_by_normal_cone > 0);
  CHECK(st.unknown_material_pixels > 0);
  CHECK(st.max_tile_lights > 16);                 // capacity 16 really needs several passes
  const CompareResult c = compare(renderRef(s.gbuffer, s.lights), uber);
  WARN("adversarial uber exact vs reference: p99 rel " << c.p99_rel << ", max rel " << c.max_rel << "; culled by cone "
       << st.culled_by_normal_cone << ", planes " << st.culled_by_clip_planes << ", stencil " << st.culled_by_stencil
       << "; max tile lights " << st.max_tile_lights << " of " << s.lights.lights.size());
  CHECK(c.p99_rel <= 1e-3);
  CHECK(c.max_rel <= 4e-3);
  CHECK(nonFiniteWords(uber) == 0);
}

TEST_CASE("uber images are identical for cull none, tile, subtile and full", "[pipeline]") {
  for (const Case& sc : scenes())
    for (const bool sg : {false, true})
      for (const CullMode m : {CullMode::None, CullMode::Tile, CullMode::Subtile}) {
        DYNAMIC_SECTION(sc.name << (sg ? " sg" : " exact") << " cull mode " << int(m) << " vs full") {
          RenderOptions base, v;
          base.specular_sg = v.specular_sg = sg;
          v.cull = m;
          FrameStats bs, vs;
          requireIdentical(*sc.scene, base, v, &bs, &vs);
          // Bounds culling removes only (light, pixel) pairs with att = 0, so those lit pairs are the
          // same; normal-cone culling (full) also drops pairs with att > 0 but N.L <= 0 (zero light).
          if (m != CullMode::None) CHECK(vs.lit_light_pixels == noneStats(*sc.scene, sg).lit_light_pixels);
          CHECK(bs.lit_light_pixels <= vs.lit_light_pixels);
          CHECK(bs.light_quads_tested <= vs.light_quads_tested);
        }
      }
}

TEST_CASE("uber images are identical with tile light capacity 16 (multi-pass) and 512", "[pipeline]") {
  for (const Case& sc : scenes())
    for (const CullMode m : {CullMode::Full, CullMode::None}) {
      DYNAMIC_SECTION(sc.name << " cull mode " << int(m)) {
        RenderOptions base, v;
        base.cull = v.cull = m;
        base.tile_light_capacity = 512;
        v.tile_light_capacity = 16;
        FrameStats bs, vs;
        requireIdentical(*sc.scene, base, v, &bs, &vs);
        CHECK(vs.tile_passes > bs.tile_passes);  // the variant really ran several passes
      }
    }
}

/// What proves that a row of optimisations.def switches its own optimisation off: a counter of
/// the work it saves (0 without it, above 0 with it on `proving_scene`), or the work it avoids.
/// Every same-bits row needs one, so a row whose switch does nothing, or two rows whose switches
/// are swapped, fail the test below.
struct SwitchEvidence {
  uint64_t FrameStats::*counter;
  bool counter_grows;  ///< false: the counter falls to 0 without it; true: it grows without it
};
const std::map<std::string, SwitchEvidence>& switchEvidence() {
  static const std::map<std::string, SwitchEvidence> m = {
      {"sky-skip", {&FrameStats::quads_sky_skipped, false}},
      {"att-skip", {&FrameStats::light_quads_att_skipped, false}},
      {"diffuse-fast", {&FrameStats::light_quads_specular, true}},  // quads without specular then evaluate it
      {"normal-cone", {&FrameStats::culled_by_normal_cone, false}},
      {"lobe-skip", {&FrameStats::light_quads_lobe_skipped, false}},
  };
  return m;
}

TEST_CASE("uber images are identical with each same-bits optimisation of optimisations.def switched off, which saves its work", "[pipeline]") {
  const char* const proving_scene = "default 640x360";
  size_t same_bits_rows = 0;
  for (const OptimisationInfo& opt : optimisations()) {
    if (!opt.same_bits) continue;
    ++same_bits_rows;
    INFO("optimisation " << opt.flag);
    REQUIRE(switchEvidence().count(opt.flag));  // a new same-bits row says here how to see it work
    const SwitchEvidence ev = switchEvidence().at(opt.flag);
    for (const Case& sc : scenes())
      for (const bool sg : {false, true}) {
        DYNAMIC_SECTION(sc.name << " without " << opt.flag << (sg ? " sg" : " exact")) {
          RenderOptions base, v;
          base.specular_sg = v.specular_sg = sg;
          disableOptimisations(opt.bit, &v);
          REQUIRE(disabledOptimisationFlags(base).empty());
          REQUIRE(disabledOptimisationFlags(v) == std::vector<std::string>{opt.flag});
          FrameStats bs, vs;
          requireIdentical(*sc.scene, base, v, &bs, &vs);
          const uint64_t with = bs.*ev.counter, without = vs.*ev.counter;
          INFO("its counter: " << with << " with it, " << without << " without");
          if (ev.counter_grows) CHECK(without >= with);
          else CHECK(without == 0);
          if (std::string(sc.name) == proving_scene) CHECK((ev.counter_grows ? without > with : with > 0));
        }
      }
  }
  CHECK(same_bits_rows == switchEvidence().size());  // no evidence left for a row that is gone
}

TEST_CASE("uber images are identical for the AVX2 and AVX-512 kernels", "[pipeline]") {
  if (!cpuSupports(KernelIsa::Avx512) || !cpuSupports(KernelIsa::Avx2)) {
    WARN("this CPU lacks AVX-512 (or AVX2): ISA exactness not tested");
    return;
  }
  for (const Case& sc : scenes())
    for (const bool sg : {false, true}) {
      DYNAMIC_SECTION(sc.name << (sg ? " sg" : " exact")) {
        RenderOptions a, b;
        a.specular_sg = b.specular_sg = sg;
        a.isa_forced = b.isa_forced = true;
        a.isa = KernelIsa::Avx2;
        b.isa = KernelIsa::Avx512;
        FrameStats as, bs;
        requireIdentical(*sc.scene, a, b, &as, &bs);
        CHECK(as.isa == KernelIsa::Avx2);
        CHECK(bs.isa == KernelIsa::Avx512);
      }
    }
}

TEST_CASE("uber images are identical with 1 and 2 workers", "[pipeline]") {
  for (const Case& sc : scenes()) {
    DYNAMIC_SECTION(sc.name) {
      RenderOptions a, b;
      a.workers = 1;
      b.workers = 2;
      FrameStats as, bs;
      requireIdentical(*sc.scene, a, b, &as, &bs);
      CHECK(as.workers == 1);
      CHECK(bs.workers == 2);
    }
  }
}

TEST_CASE("uber images are identical with the calling thread as worker 0 and with every worker a thread of its own", "[pipeline]") {
  for (const Case& sc : scenes()) {
    DYNAMIC_SECTION(sc.name) {
      RenderOptions a, b;
      a.workers = b.workers = 2;
      b.caller_renders = false;
      FrameStats as, bs;
      requireIdentical(*sc.scene, a, b, &as, &bs);
      CHECK(as.workers == 2);
      CHECK(bs.workers == 2);
      CHECK(as.subtiles_per_key == bs.subtiles_per_key);
    }
  }
}

TEST_CASE("uber images do not depend on the calling thread's rounding mode or denormal flags", "[pipeline]") {
  // The frame's setup (double-precision light conversion, float rounding of positions and
  // bounds) runs on the calling thread: it must not take the caller's MXCSR.
  const Scene s = makeDefaultScene(DefaultSceneParams{320, 180, 512, 3});
  RenderOptions o;
  o.workers = 2;
  FrameStats base_stats, odd_stats;
  const HdrImage base = renderUber(s.gbuffer, s.lights, o, &base_stats);
  std::string err;
  HdrImage odd;
  bool ok = false;
  {
    const ScopedMxcsr round_toward_zero(_mm_getcsr() | kMxcsrRoundTowardZero);
    std::unique_ptr<FrameRenderer> r = FrameRenderer::create(o, &err);
    ok = r && r->render(s.gbuffer, s.lights, &odd, &odd_stats, &err);
  }
  REQUIRE(ok);
  INFO("first difference: " << firstDifference(base, odd));
  CHECK(differingPixels(base, odd) == 0);
  CHECK(base_stats.tile_light_refs == odd_stats.tile_light_refs);
}

TEST_CASE("uber renders the same frame twice by one renderer identically, with the same per-key counts", "[pipeline]") {
  for (const Case& sc : scenes()) {
    DYNAMIC_SECTION(sc.name) {
      std::string err;
      std::unique_ptr<FrameRenderer> r = FrameRenderer::create({}, &err);
      REQUIRE(r != nullptr);
      HdrImage a, b, other;
      FrameStats sa, sb;
      REQUIRE(r->render(sc.scene->gbuffer, sc.scene->lights, &a, &sa, &err));
      // A different frame in between must leave no state behind.
      const Scene& between = sc.scene == &adversarialScene() ? defaultScene(640, 360) : adversarialScene();
      REQUIRE(r->render(between.gbuffer, between.lights, &other, nullptr, &err));
      REQUIRE(r->render(sc.scene->gbuffer, sc.scene->lights, &b, &sb, &err));
      INFO("first difference: " << firstDifference(a, b));
      CHECK(differingPixels(a, b) == 0);
      CHECK(sa.lit_light_pixels == sb.lit_light_pixels);
      // The per-key subtile counts restart each frame (only the keys a frame saw are cleared).
      CHECK(sa.subtiles_per_key == sb.subtiles_per_key);
      uint64_t subtiles = 0;
      for (const auto& [key, count] : sb.subtiles_per_key) subtiles += count;
      CHECK(subtiles == sb.subtiles);
    }
  }
}
