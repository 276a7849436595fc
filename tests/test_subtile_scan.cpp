// tests/test_subtile_scan.cpp — scanSubtile's vector path (full subtiles) and per-pixel path give the
// facts a brute-force pass over the subtile's live pixels gives, on random tiles with sky, unknown
// materials, specular and stencil bytes, narrow and wide normals, and partial subtiles.
#include <algorithm>
#include <cstdint>
#include <vector>

#include <catch2/catch.hpp>

#include "master_shader/shading_constants.h"
#include "overlay_runtime/subtile_scan.h"
#include "permutations/permutation_key.h"
#include "scene/gbuffer.h"
#include "tests/cull_test_helpers.h"

using namespace tileshade;
using namespace tileshade::cull_test;

namespace {

// What the scan must find, computed one pixel at a time from the definitions (features.def's
// material bits through materialFeatureBit, sky as Z >= kSkyThreshold).
struct Facts {
  bool any_sky = false, any_geometry = false, any_specular = false;
  uint32_t zmin = 0xFFFFFFFFu, zmax = 0, mats = 0, unknown = 0;
  uint32_t st_or = 0, st_and = 0xFFu;
  uint32_t n_lo[3] = {255, 255, 255}, n_hi[3] = {0, 0, 0};
};

Facts bruteForce(const std::vector<uint32_t> (&planes)[TS_GBUFFER_PLANES], int sx, int sy, int w, int h) {
  Facts f;
  f.any_sky = w < int(TS_SUBTILE_W) || h < int(TS_SUBTILE_H);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(sy * int(TS_SUBTILE_H) + y) * TS_TILE_SIZE + size_t(sx * int(TS_SUBTILE_W) + x);
      const uint32_t zw = planes[TS_GBZ][i];
      if (zw >= kSkyThreshold) {
        f.any_sky = true;
        continue;
      }
      f.any_geometry = true;
      f.zmin = std::min(f.zmin, zw >> 8);
      f.zmax = std::max(f.zmax, zw >> 8);
      const uint32_t id = planes[TS_GB2][i] >> 24;
      f.mats |= materialFeatureBit(id);
      f.unknown += id >= TS_MATERIAL_COUNT;
      f.any_specular |= (planes[TS_GB1][i] >> 24) != 0 || id == TS_MATERIAL_METALLIC;
      f.st_or |= zw & 0xFFu;
      f.st_and &= zw & 0xFFu;
      for (int c = 0; c < 3; ++c) {
        const uint32_t b = (planes[TS_GB0][i] >> (8 * c)) & 0xFFu;
        f.n_lo[c] = std::min(f.n_lo[c], b);
        f.n_hi[c] = std::max(f.n_hi[c], b);
      }
    }
  return f;
}

void checkFacts(const SubtileScan& s, const Facts& f) {
  CHECK(s.any_sky == f.any_sky);
  REQUIRE(s.any_geometry == f.any_geometry);
  CHECK(s.material_bits == f.mats);
  CHECK(s.unknown_material_pixels == f.unknown);
  CHECK(s.any_specular == f.any_specular);
  CHECK(uint32_t(s.stencil_or) == f.st_or);
  CHECK(uint32_t(s.stencil_and) == f.st_and);
  if (f.any_geometry) {
    CHECK(s.zmin == f.zmin);
    CHECK(s.zmax == f.zmax);
  }
  for (int c = 0; c < 3; ++c) {
    CHECK(((s.normal_lo >> (8 * c)) & 0xFFu) == f.n_lo[c]);
    CHECK(((s.normal_hi >> (8 * c)) & 0xFFu) == f.n_hi[c]);
  }
}

}  // namespace

static_assert(materialIdsAreBits(), "the vector path runs only while material ids are their bits");

TEST_CASE("scan: the vector and per-pixel scans of a subtile give a brute-force pass's facts", "[scan]") {
  Rng rng(11);
  const View view = makeView(false);
  std::vector<uint32_t> planes[TS_GBUFFER_PLANES];
  for (auto& p : planes) p.assign(size_t(TS_TILE_SIZE) * TS_TILE_SIZE, 0u);
  size_t full = 0, partial = 0, with_unknown = 0, with_sky = 0, without_specular = 0, metallic_only = 0,
         top_depth = 0, mixed_stencil = 0;
  for (int round = 0; round < 300; ++round) {
    // Each round draws how likely each fact is, so that rounds with none of a kind (no sky, no
    // specular, one material) come up as well as mixed ones.
    const int sky_in = uniInt(rng, 0, 3) == 0 ? 0 : uniInt(rng, 1, 8);  // 1 in sky_in pixels is sky
    const int unknown_in = uniInt(rng, 0, 2) == 0 ? 0 : uniInt(rng, 1, 40);
    // Specular from GB1's byte and from the metallic id, drawn apart (either alone must show).
    const bool gb1_specular = uniInt(rng, 0, 2) == 0, metallic = uniInt(rng, 0, 2) == 0;
    const int materials = uniInt(rng, 1, int(TS_MATERIAL_COUNT));
    const uint32_t n_base = uint32_t(uniInt(rng, 0, 255)), n_spread = uint32_t(uniInt(rng, 0, 255));
    // Some rounds put every live depth at the top of the range, just below sky.
    const uint32_t z_base = round % 5 == 4 ? 0xFFFFF0u : uint32_t(uniInt(rng, 0, 0xFFFF00));
    // A few stencil values a round, so the OR and the AND of a subtile's are not all bits and none.
    uint32_t stencils[3];
    for (uint32_t& v : stencils) v = uint32_t(uniInt(rng, 0, 255));
    const int stencil_kinds = uniInt(rng, 1, 3);
    for (size_t i = 0; i < planes[TS_GBZ].size(); ++i) {
      const bool sky = sky_in > 0 && uniInt(rng, 1, sky_in) == 1;
      const uint32_t stencil = stencils[uniInt(rng, 0, stencil_kinds - 1)];
      planes[TS_GBZ][i] = sky ? kSkyThreshold + uint32_t(uniInt(rng, 0, 255))
                              : (std::min<uint32_t>(0xFFFFFE, z_base + uint32_t(uniInt(rng, 0, 0xFF))) << 8) | stencil;
      uint32_t id = uint32_t(uniInt(rng, 0, materials - 1));
      if (unknown_in > 0 && uniInt(rng, 1, unknown_in) == 1) id = uint32_t(uniInt(rng, int(TS_MATERIAL_COUNT), 255));
      if (!metallic && id == TS_MATERIAL_METALLIC) id = TS_MATERIAL_STANDARD;
      planes[TS_GB2][i] = (id << 24) | uint32_t(uniInt(rng, 0, 0xFFFFFF));
      planes[TS_GB1][i] = (gb1_specular && uniInt(rng, 0, 3) == 0 ? uint32_t(uniInt(rng, 1, 255)) << 24 : 0u) |
                          uint32_t(uniInt(rng, 0, 0xFFFFFF));
      uint32_t n = uint32_t(uniInt(rng, 0, 255)) << 24;
      for (int c = 0; c < 3; ++c)
        n |= std::min<uint32_t>(255, n_base + uint32_t(uniInt(rng, 0, int(n_spread)))) << (8 * c);
      planes[TS_GB0][i] = n;
    }
    const uint32_t* in[TS_GBUFFER_PLANES];
    for (int p = 0; p < TS_GBUFFER_PLANES; ++p) in[p] = planes[p].data();
    // A tile at the frame's origin; one round in four cuts the frame through the last subtiles.
    const bool cut = round % 4 == 3;
    const int fw = cut ? uniInt(rng, int(TS_SUBTILE_W) + 1, int(TS_TILE_SIZE)) : int(TS_TILE_SIZE);
    const int fh = cut ? uniInt(rng, 3 * int(TS_SUBTILE_H) + 1, int(TS_TILE_SIZE)) : int(TS_TILE_SIZE);
    for (int s = 0; s < 8; ++s) {
      const int sx = s & 1, sy = s >> 1;
      const int w = std::clamp(fw - sx * int(TS_SUBTILE_W), 0, int(TS_SUBTILE_W));
      const int h = std::clamp(fh - sy * int(TS_SUBTILE_H), 0, int(TS_SUBTILE_H));
      const Facts facts = bruteForce(planes, sx, sy, w, h);
      INFO("round " << round << " subtile " << s << " size " << w << "x" << h);
      for (bool per_pixel : {false, true}) {
        INFO("per_pixel " << per_pixel);
        SubtileScan scan;
        scanSubtile(in, sx, sy, 0, 0, fw, fh, view.rel, &scan, per_pixel);
        REQUIRE(scan.width == w);
        REQUIRE(scan.height == h);
        checkFacts(scan, facts);
      }
      (w == int(TS_SUBTILE_W) && h == int(TS_SUBTILE_H) ? full : partial) += 1;
      with_unknown += facts.unknown > 0;
      with_sky += facts.any_sky;
      without_specular += facts.any_geometry && !facts.any_specular;
      metallic_only += facts.any_specular && !gb1_specular;
      top_depth += facts.any_geometry && facts.zmax >= 0xFFFFF0u;
      mixed_stencil += facts.any_geometry && facts.st_or != 0xFFu && facts.st_or != facts.st_and;
    }
  }
  // Both paths and each kind of subtile were exercised.
  CHECK(full > 1000);
  CHECK(partial > 100);
  CHECK(with_unknown > 200);
  CHECK(with_sky > 200);
  CHECK(without_specular > 200);
  CHECK(metallic_only > 100);
  CHECK(top_depth > 100);
  CHECK(mixed_stencil > 100);
}
