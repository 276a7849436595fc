// tests/test_perm_parity.cpp — `--mode perm` produces the übershader's bits: exact, superset and
// übershader resolutions, every cull level, tight overlay budgets, corrupted catalogs, W^X.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "permutations/content_hash.h"
#include "scene/atomic_file.h"
#include "tests/perm_test_support.h"
#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::test;
using tileshade::pipeline::defaultScene;

namespace {

KernelIsa testIsa() { return cpuSupports(KernelIsa::Avx512) ? KernelIsa::Avx512 : KernelIsa::Avx2; }

// A catalog of the default scene's most frequent keys (both modes) plus the übershaders: most
// subtiles resolve exactly, the rest to a superset or the übershader.
const std::string& partialCatalogDir() {
  static const std::string dir = [] {
    const Scene& s = defaultScene(640, 360);
    std::vector<PermutationKey> keys = topKeys(s.gbuffer, s.lights, 10, false);
    for (PermutationKey k : topKeys(s.gbuffer, s.lights, 4, true)) keys.push_back(k);
    return buildCatalogDir("perm_partial_catalog", keys, testIsa());
  }();
  return dir;
}

RenderOptions permOptions(std::shared_ptr<const Catalog> c, RenderOptions o = {}) {
  o.mode = RenderMode::Perm;
  o.catalog = std::move(c);
  return o;
}

}  // namespace

TEST_CASE("perm is bit-identical to uber on the default scene through exact, superset and uber resolutions", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  for (bool sg : {false, true}) {
    const Scene& s = defaultScene(640, 360);
    RenderOptions u;
    u.specular_sg = sg;
    FrameStats fs;
    const HdrImage perm = renderWith(s.gbuffer, s.lights, permOptions(catalog, u), &fs);
    const HdrImage uber = renderWith(s.gbuffer, s.lights, u);
    INFO("sg " << sg << " exact " << fs.overlay.resolved_exact << " superset " << fs.overlay.resolved_superset
               << " uber " << fs.overlay.resolved_uber);
    CHECK(differingWords(perm, uber) == 0);
    CHECK(fs.overlay.resolved_exact > 0);
    CHECK(fs.overlay.resolved_superset + fs.overlay.resolved_uber > 0);
  }
}

TEST_CASE("perm is bit-identical to uber at odd sizes", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  for (auto [w, h] : {std::pair{1, 1}, {37, 23}, {1000, 563}}) {
    const Scene& s = defaultScene(w, h);
    CHECK(differingWords(renderWith(s.gbuffer, s.lights, permOptions(catalog)),
                         renderWith(s.gbuffer, s.lights, RenderOptions{})) == 0);
  }
}

TEST_CASE("perm is bit-identical to uber at every cull level and with multi-pass tiles", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  const Scene& s = defaultScene(640, 360);
  const HdrImage uber = renderWith(s.gbuffer, s.lights, RenderOptions{});
  for (CullMode c : {CullMode::None, CullMode::Tile, CullMode::Subtile}) {
    RenderOptions o;
    o.cull = c;
    CHECK(differingWords(renderWith(s.gbuffer, s.lights, permOptions(catalog, o)), uber) == 0);
  }
  RenderOptions small;
  small.tile_light_capacity = 16;
  CHECK(differingWords(renderWith(s.gbuffer, s.lights, permOptions(catalog, small)), uber) == 0);
}

TEST_CASE("perm is bit-identical to uber with a normal-cone threshold, which changes the image", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  const Scene& s = defaultScene(640, 360);
  RenderOptions o;
  o.normal_cone_max_nl = 0.2;
  FrameStats loose, ship;
  const HdrImage uber = renderWith(s.gbuffer, s.lights, o, &loose);
  CHECK(differingWords(renderWith(s.gbuffer, s.lights, permOptions(catalog, o)), uber) == 0);
  const HdrImage shipping = renderWith(s.gbuffer, s.lights, RenderOptions{}, &ship);
  CHECK(differingWords(uber, shipping) > 0);
  CHECK(loose.culled_by_normal_cone > ship.culled_by_normal_cone);
}

TEST_CASE("perm renders identically when the overlay area holds only the übershader", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  const int uber = catalog->find(uberKey(PermutationKey{}), testIsa());
  REQUIRE(uber >= 0);
  const Scene& s = defaultScene(640, 360);
  RenderOptions o;
  o.overlay_bytes = (catalog->entries()[size_t(uber)].info.code_size + 63) / 64 * 64;
  FrameStats fs;
  const HdrImage perm = renderWith(s.gbuffer, s.lights, permOptions(catalog, o), &fs);
  CHECK(differingWords(perm, renderWith(s.gbuffer, s.lights, RenderOptions{})) == 0);
  CHECK(fs.overlay.too_large > 0);       // nothing else fits beside the pinned übershader
  CHECK(fs.overlay.evictions == 0);
}

TEST_CASE("perm with LRU, flush-all and ungrouped subtiles gives the same image", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  const Scene& s = defaultScene(640, 360);
  const HdrImage uber = renderWith(s.gbuffer, s.lights, RenderOptions{});
  RenderOptions flush, ungrouped;
  flush.eviction = EvictionPolicy::FlushAll;
  flush.overlay_bytes = 32 * 1024;
  ungrouped.group_by_key = false;
  CHECK(differingWords(renderWith(s.gbuffer, s.lights, permOptions(catalog, flush)), uber) == 0);
  CHECK(differingWords(renderWith(s.gbuffer, s.lights, permOptions(catalog, ungrouped)), uber) == 0);
}

TEST_CASE("perm --strict fails on a subtile without an exact permutation", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  const Scene& s = defaultScene(640, 360);
  RenderOptions o = permOptions(catalog);
  o.strict = true;
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  REQUIRE(r);
  HdrImage img;
  FrameStats fs;
  CHECK_FALSE(r->render(s.gbuffer, s.lights, &img, &fs, &err));
  CHECK(err.find("--strict") != std::string::npos);
}

TEST_CASE("perm keeps code memory W^X while rendering", "[perm]") {
  const auto catalog = loadCatalog(partialCatalogDir());
  const Scene& s = defaultScene(160, 90);
  std::string err;
  auto r = FrameRenderer::create(permOptions(catalog), &err);
  REQUIRE(r);
  HdrImage img;
  FrameStats fs;
  REQUIRE(r->render(s.gbuffer, s.lights, &img, &fs, &err));
  const std::string bad = writableExecutableMappings();
  INFO(bad);
  CHECK(bad.empty());
}
