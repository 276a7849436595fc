// tests/test_light_bounds_batch.cpp — the fast forms of the subtile culling stages give the scalar
// decisions: the batched bounds (lightTouchesRegion's, at random and where it flips, from the
// FrameLights and from the bins' precomputed inputs) and the stencil set (a brute-force pass's).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/light_bounds_batch.h"
#include "overlay_runtime/subtile_scan.h"
#include "scene/gbuffer.h"
#include "tests/cull_test_helpers.h"

using namespace tileshade;
using namespace tileshade::cull_test;

namespace {

uint8_t scalarKeeps(const FrameLight& f, const Rect& q, const RegionBounds& rb) {
  return f.overlapsRect(q.x0, q.y0, q.x1, q.y1) && lightTouchesRegion(f, rb);
}

struct Agreement {
  size_t compared = 0, kept = 0, disagreements = 0;
  std::string first;
};

void compareBatch(const LightBoundsBatch& batch, const std::vector<const FrameLight*>& lights, const Rect& q,
                  const RegionBounds& rb, Agreement* a);
void compareTraits(const LightBoundsBatch& batch, const std::vector<const FrameLight*>& lights, Agreement* a);

// Every light of `lights` in runs [begin, end) of several offsets (lanes that start mid-batch), in
// a batch of their FrameLights (assign) and in one gathered from their precomputed inputs
// (assignGathered, as a tile's bin does: every second light, then all of them, by frame index),
// gathered and compacted eight lanes at a time and one field at a time (transposed_gather).
void compareAll(const std::vector<const FrameLight*>& lights, const Rect& q, const RegionBounds& rb, Agreement* a) {
  std::vector<LightBoundsBatch::Input> inputs(lights.size());
  std::vector<LightBoundsBatch::Traits> traits(lights.size());
  for (size_t g = 0; g < lights.size(); ++g) traits[g] = LightBoundsBatch::inputOf(*lights[g], &inputs[g]);
  for (const bool transposed : {true, false}) {
    const std::string how = transposed ? " (eight lanes at a time)" : " (one field at a time)";
    LightBoundsBatch batch;
    batch.transposed_gather = transposed;
    batch.assign(lights.data(), lights.size());
    compareTraits(batch, lights, a);
    compareBatch(batch, lights, q, rb, a);
    for (const size_t step : {size_t(2), size_t(1)}) {
      std::vector<uint32_t> index;
      std::vector<const FrameLight*> picked;
      for (size_t g = step - 1; g < lights.size(); g += step) index.push_back(uint32_t(g)), picked.push_back(lights[g]);
      LightBoundsBatch gathered;
      gathered.transposed_gather = transposed;
      gathered.assignGathered(inputs.data(), traits.data(), lights.data(), index.data(), index.size());
      if (!std::equal(picked.begin(), picked.end(), gathered.lights()) && a->disagreements++ == 0)
        a->first = "assignGathered looked up other lights" + how;
      compareTraits(gathered, picked, a);
      compareBatch(gathered, picked, q, rb, a);
    }
    // Compacted twice (every third light dropped, as the tile cull drops its rejects; then a
    // pattern of every 8-lane mask in turn): the survivors' lanes and traits, in order.
    std::vector<const FrameLight*> current(lights);
    for (int round = 0; round < 2; ++round) {
      std::vector<uint8_t> keep(current.size());
      std::vector<const FrameLight*> kept;
      for (size_t g = 0; g < current.size(); ++g) {
        keep[g] = round == 0 ? g % 3 != 1 : ((g / 8 * 37) >> (g % 8) & 1u);
        if (keep[g]) kept.push_back(current[g]);
      }
      batch.compact(keep.data(), kept.data());
      if (batch.size() != kept.size() && a->disagreements++ == 0) a->first = "compact kept another count" + how;
      compareTraits(batch, kept, a);
      compareBatch(batch, kept, q, rb, a);
      current = kept;
    }
  }
}

// Each lane's traits are inputOf's for its light (what the subtile stage reads instead of it).
void compareTraits(const LightBoundsBatch& batch, const std::vector<const FrameLight*>& lights, Agreement* a) {
  for (size_t i = 0; i < lights.size(); ++i) {
    LightBoundsBatch::Input in;
    const LightBoundsBatch::Traits want = LightBoundsBatch::inputOf(*lights[i], &in), got = batch.traits(i);
    if (got != want && a->disagreements++ == 0)
      a->first = "light " + std::to_string(i) + ": its lane's traits are not its own";
  }
}

void compareBatch(const LightBoundsBatch& batch, const std::vector<const FrameLight*>& lights, const Rect& q,
                  const RegionBounds& rb, Agreement* a) {
  const size_t n = lights.size();
  for (auto [begin, end] : {std::pair{size_t(0), n}, std::pair{size_t(3), n}, std::pair{n / 2, n},
                            std::pair{size_t(1), n > 5 ? n - 5 : n}, std::pair{n / 3, n / 3 + 9}}) {
    end = std::min(end, n);
    if (begin > end) continue;
    std::vector<uint8_t> keep(end - begin + 8, 2);  // 8 guard bytes past the run must stay 2
    batch.touches(rb, q.x0, q.y0, q.x1, q.y1, begin, end, keep.data());
    for (size_t g = end - begin; g < keep.size(); ++g)
      if (keep[g] != 2 && a->disagreements++ == 0) a->first = "wrote past the run's end";
    for (size_t i = begin; i < end; ++i) {
      const uint8_t want = scalarKeeps(*lights[i], q, rb);
      ++a->compared;
      a->kept += want;
      if (keep[i - begin] != want && a->disagreements++ == 0)
        a->first = "light " + std::to_string(i) + " type " + std::to_string(lights[i]->type) + ": batch " +
                   std::to_string(keep[i - begin]) + ", scalar " + std::to_string(want);
    }
  }
}

}  // namespace

TEST_CASE("the batched bounds stage keeps exactly the lights lightTouchesRegion keeps", "[cull]") {
  struct Case { bool ortho; glm::dvec3 eye, target; double fov, z_far; };
  const Case cases[] = {{false, {3.0, 2.0, 10.0}, {0.0, 0.5, 0.0}, 60.0, kFar},
                        {false, {-40.0, 7.0, 25.0}, {10.0, -3.0, -30.0}, 110.0, 5000.0},
                        {true, {3.0, 2.0, 10.0}, {0.0, 0.5, 0.0}, 60.0, kFar}};
  Agreement a;
  Rng rng(2026);
  for (const Case& c : cases) {
    const View v = makeView(c.ortho, c.eye, c.target, c.fov, c.z_far);
    for (int ri = 0; ri < 60; ++ri) {
      const Rect q = randomRect(rng, v);
      const std::array<glm::dvec3, 8> corners = exactCorners(v, q);
      LightList list;
      for (int i = 0; i < 203; ++i) {  // not a multiple of 8: a partial last batch
        const glm::dvec3 anchor = uniInt(rng, 0, 1) ? corners[size_t(uniInt(rng, 0, 7))] : position(v, randomSample(rng, q));
        list.lights.push_back(randomLight(rng, v, anchor));
      }
      FrameSetup fs;
      std::string err;
      REQUIRE(prepareFrame(v.g, list, &fs, &err, /*camera_cull=*/false));
      std::vector<const FrameLight*> lights;
      for (const auto& per_type : fs.lights)
        for (const FrameLight& f : per_type) lights.push_back(&f);
      const RegionBounds rb = regionBounds(fs.camera, kW, kH, q.x0, q.y0, q.x1, q.y1, q.zmin, q.zmax);
      compareAll(lights, q, rb, &a);
    }
  }
  INFO(a.first);
  CHECK(a.disagreements == 0);
  // Both outcomes are exercised in quantity.
  CHECK(a.kept > a.compared / 10);
  CHECK(a.compared - a.kept > a.compared / 10);
}

TEST_CASE("the batched bounds stage agrees with lightTouchesRegion at the radius where it flips", "[cull]") {
  // Point lights (the lanes decide alone) and spot lights (the lanes' sphere test, then the scalar
  // cone; a spot with a half-angle of 90 degrees or more has no cone test): find by bisection the
  // float radius where the scalar test starts to keep the light, then compare the ulps around it,
  // where a single rounding difference of the lanes would show.
  const View v = makeView(false);
  Rng rng(77);
  Agreement a;
  size_t flips = 0;
  for (int ri = 0; ri < 80; ++ri) {
    const Rect q = randomRect(rng, v);
    const RegionBounds rb = regionBounds(v.rel, kW, kH, q.x0, q.y0, q.x1, q.y1, q.zmin, q.zmax);
    std::vector<FrameLight> owned;
    for (int li = 0; li < 16; ++li) {
      FrameLight f;
      f.type = li % 3 == 0 ? TS_LIGHT_POINT : TS_LIGHT_SPOT;
      f.spot_cos_outer = li % 3 == 2 ? 0.8f : -1.0f, f.spot_sin_outer = li % 3 == 2 ? 0.6f : 0.0f;
      const glm::vec3 dir = glm::vec3(unitVec(rng));
      f.seg_a = f.seg_b = f.sphere_center = rb.center + dir * rb.radius * float(uni(rng, 1.05, 4.0));
      f.spot_axis = glm::normalize(glm::vec3(unitVec(rng)) * 0.3f - dir);  // roughly towards the region
      f.cull_inputs_finite = 1;
      f.rect_x0 = 0, f.rect_y0 = 0, f.rect_x1 = kW, f.rect_y1 = kH;
      float lo = 0.0f, hi = 4.0f * rb.radius + glm::length(f.seg_a - rb.center);
      auto keeps = [&](float r) {
        f.reach = f.sphere_radius = r;
        return lightTouchesRegion(f, rb);
      };
      if (keeps(lo) || !keeps(hi)) continue;
      for (int it = 0; it < 200 && std::nextafter(lo, hi) < hi; ++it) {
        const float mid = lo + (hi - lo) * 0.5f;
        (keeps(mid) ? hi : lo) = mid;
      }
      ++flips;
      float r = lo;
      for (int k = 0; k < 4; ++k) r = std::nextafter(r, 0.0f);
      for (int k = 0; k < 9; ++k, r = std::nextafter(r, 1e30f)) {
        f.reach = f.sphere_radius = r;
        owned.push_back(f);
      }
    }
    std::vector<const FrameLight*> lights;
    for (const FrameLight& f : owned) lights.push_back(&f);
    compareAll(lights, q, rb, &a);
  }
  INFO(a.first);
  CHECK(flips > 500);
  CHECK(a.disagreements == 0);
  CHECK(a.kept > a.compared / 4);
  CHECK(a.compared - a.kept > a.compared / 4);
}

TEST_CASE("the batched bounds stage agrees with lightTouchesRegion on non-finite and overflowing inputs", "[cull]") {
  const View v = makeView(false);
  const Rect q{640, 320, 672, 336, depthAt(v, 5.0), depthAt(v, 8.0)};
  RegionBounds rb = bounds(v, q);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::vector<FrameLight> owned;
  const glm::vec3 centres[] = {glm::vec3(1e5f), glm::vec3(nan, 0, 0), glm::vec3(0, inf, 0),
                               glm::vec3(3e38f, 3e38f, -3e38f), glm::vec3(1e38f, -2e37f, 5e37f),
                               glm::vec3(-1e30f, 1e30f, 1e29f), rb.center};
  // Reaches whose square or sums overflow: Inf and NaN inside the plane, Arvo and axis tests.
  const float reaches[] = {1.0f, 3e19f, 2e38f};
  for (const uint8_t type : {uint8_t(TS_LIGHT_POINT), uint8_t(TS_LIGHT_SPOT), uint8_t(TS_LIGHT_LINE)})
    for (const glm::vec3& c : centres)
      for (const float reach : reaches)
        for (const int8_t finite_flag : {int8_t(-1), int8_t(0), int8_t(1)}) {
          FrameLight f;
          f.type = type;
          f.seg_a = f.sphere_center = c;
          f.seg_b = c + glm::vec3(1, 0, 0);
          f.reach = f.sphere_radius = reach;
          f.spot_axis = glm::vec3(0, 0, 1);
          f.spot_cos_outer = 0.9f, f.spot_sin_outer = std::sqrt(1.0f - 0.81f);
          f.rect_x0 = 0, f.rect_y0 = 0, f.rect_x1 = kW, f.rect_y1 = kH;
          // -1: computed per test; 0/1 as prepareFrame would set it (1 only when it is true).
          f.cull_inputs_finite = finite_flag == 1 && !lightCullInputsFinite(f) ? int8_t(0) : finite_flag;
          owned.push_back(f);
        }
  std::vector<const FrameLight*> lights;
  for (const FrameLight& f : owned) lights.push_back(&f);
  Agreement a;
  compareAll(lights, q, rb, &a);
  rb.corner_l1_max = -1.0f;  // finite, but its error scale left to be computed on each test
  compareAll(lights, q, rb, &a);
  rb.inputs_finite = -1;  // a hand-made region
  rb.corner_l1_max = -1.0f;
  compareAll(lights, q, rb, &a);
  rb.center.x = nan;  // a non-finite one
  rb.inputs_finite = 0;
  compareAll(lights, q, rb, &a);
  INFO(a.first);
  CHECK(a.disagreements == 0);
  CHECK(a.kept > 0);
  CHECK(a.kept < a.compared);
}

TEST_CASE("the bounds lanes gathered and compacted eight at a time hold each light's own inputs, for every 8-lane mask", "[cull]") {
  // 256 groups of eight (group k keeps the lanes of mask k) and a tail of five; inputs whose
  // every field names its light, gathered in reverse frame order; both ways of moving lanes.
  const size_t n = 256 * 8 + 5;
  std::vector<FrameLight> records(n);
  std::vector<const FrameLight*> by_index(n);
  std::vector<LightBoundsBatch::Input> inputs(n);
  std::vector<LightBoundsBatch::Traits> traits(n);
  std::vector<uint32_t> index(n);
  for (size_t g = 0; g < n; ++g) {
    const float f = float(g);
    const int32_t k = int32_t(g);
    by_index[g] = &records[g];
    inputs[g] = LightBoundsBatch::Input{f + 0.25f, 2.0f * f, -f, f + 0.5f, k, k + 1, -k, 3 * k};
    traits[g].kind = int8_t(g % 3);
    traits[g].stencil_mask = uint8_t(g * 7);
    traits[g].flags = uint8_t(g % 4);
    index[g] = uint32_t(n - 1 - g);
  }
  std::vector<uint8_t> keep(n);
  for (size_t i = 0; i < n; ++i) keep[i] = i < 256 * 8 ? uint8_t((i / 8) >> (i % 8) & 1u) : uint8_t(0x15u >> (i - 256 * 8) & 1u);
  for (const bool transposed : {true, false}) {
    INFO((transposed ? "eight lanes at a time" : "one field at a time"));
    LightBoundsBatch batch;
    batch.transposed_gather = transposed;
    batch.assignGathered(inputs.data(), traits.data(), by_index.data(), index.data(), n);
    REQUIRE(batch.size() == n);
    for (size_t i = 0; i < n; ++i) {
      INFO("lane " << i);
      REQUIRE(batch.lane(i) == inputs[index[i]]);
      REQUIRE(batch.traits(i) == traits[index[i]]);
      REQUIRE(batch.lights()[i] == by_index[index[i]]);
    }
    std::vector<const FrameLight*> kept;
    std::vector<uint32_t> kept_g;
    for (size_t i = 0; i < n; ++i)
      if (keep[i]) kept.push_back(by_index[index[i]]), kept_g.push_back(index[i]);
    batch.compact(keep.data(), kept.data());
    REQUIRE(batch.size() == kept.size());
    for (size_t m = 0; m < kept.size(); ++m) {
      INFO("kept lane " << m);
      REQUIRE(batch.lane(m) == inputs[kept_g[m]]);
      REQUIRE(batch.traits(m) == traits[kept_g[m]]);
    }
  }
}

TEST_CASE("a subtile's stencil queries equal a brute-force pass over its live pixels", "[cull]") {
  // The stencil stage (scanSubtile's OR and AND of the live stencils, the value set built on first
  // use) on a local-store Z plane (stride 64) of random stencils with sky pixels and partial
  // subtiles, against every mask.
  Rng rng(5);
  const View view = makeView(false);
  std::vector<uint32_t> z(size_t(TS_TILE_SIZE) * TS_TILE_SIZE), zeros(z.size(), 0u);
  size_t checked = 0, all_true = 0, all_false = 0;
  for (int round = 0; round < 40; ++round) {
    const int distinct = uniInt(rng, 1, round % 4 == 0 ? 200 : 4);
    std::vector<uint32_t> values(static_cast<size_t>(distinct));
    for (uint32_t& v : values) v = uint32_t(uniInt(rng, 0, 255));
    for (uint32_t& w : z)
      w = uniInt(rng, 0, 5) == 0 ? kSkyThreshold + uint32_t(uniInt(rng, 0, 255))
                                 : (uint32_t(uniInt(rng, 0, 0xFFFF)) << 8) | values[size_t(uniInt(rng, 0, distinct - 1))];
    // The real scan of subtile (sx, 0) of a tile at the frame's origin, the frame cut so that the
    // subtile is sometimes partial.
    const int sx = round & 1;
    const int w = round % 3 == 0 ? uniInt(rng, 1, int(TS_SUBTILE_W)) : int(TS_SUBTILE_W);
    const int h = round % 5 == 0 ? uniInt(rng, 1, int(TS_SUBTILE_H)) : int(TS_SUBTILE_H);
    const uint32_t* planes[TS_GBUFFER_PLANES];
    for (int p = 0; p < TS_GBUFFER_PLANES; ++p) planes[p] = zeros.data();
    planes[TS_GBZ] = z.data();
    SubtileScan scanned;
    scanSubtile(planes, sx, 0, 0, 0, sx * int(TS_SUBTILE_W) + w, h, view.rel, &scanned);
    REQUIRE(scanned.width == w);
    REQUIRE(scanned.height == h);
    SubtileScan slow = scanned;  // the same without the AND shortcut: the value set decides
    slow.stencil_and = 0;
    const SubtileScan& sc = scanned;
    for (int mask = 1; mask < 256; ++mask) {
      bool any = false, all = true;
      for (int y = 0; y < sc.height; ++y)
        for (int x = 0; x < sc.width; ++x) {
          const uint32_t word = sc.stencil_plane[size_t(y) * TS_TILE_SIZE + size_t(x)];
          if (word >= kSkyThreshold) continue;
          const bool match = (word & uint32_t(mask)) != 0;
          any |= match;
          all &= match;
        }
      INFO("round " << round << " mask " << mask);
      REQUIRE(sc.stencilAnyMatch(uint8_t(mask)) == any);
      if (any) {  // the stage asks only then
        REQUIRE(sc.stencilAllMatch(uint8_t(mask)) == all);
        REQUIRE(slow.stencilAllMatch(uint8_t(mask)) == all);
      }
      ++checked;
      all_true += any && all;
      all_false += any && !all;
    }
  }
  CHECK(all_true > checked / 20);
  CHECK(all_false > checked / 20);
}
