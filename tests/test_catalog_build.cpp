// tests/test_catalog_build.cpp — tileshade::api::buildCatalog() (include/tileshade/catalog_build.h):
// a key list built at run time into a catalog the public renderer uses.
#include <catch2/catch.hpp>

#include <filesystem>

#include "overlay_runtime/frame_renderer.h"
#include "permutations/permutation_key.h"
#include "scene/atomic_file.h"
#include "scene/default_scene.h"
#include "tests/support/test_paths.h"
#include "tileshade/catalog_build.h"
#include "tileshade/scene_files.h"

namespace api = tileshade::api;

namespace {

// The content cache the tree's embedded blobs were built through: keys they share compile nothing.
api::CatalogBuildOptions options(const std::string& name) {
  api::CatalogBuildOptions o;
  o.out_dir = tileshade::test::scratchDir(name);
  o.cache_dir = TILESHADE_BLOB_CACHE;
  o.isas = {"best"};
  o.jobs = 2;
  return o;
}

std::vector<uint16_t> renderWith(api::KernelMode mode, const api::Catalog& catalog, const api::GBufferImage& g,
                                 const std::vector<api::Light>& lights, api::RenderStatistics* stats) {
  api::RendererOptions o;
  o.kernels = mode;
  o.workers = 2;
  std::string err;
  auto r = api::Renderer::create(o, catalog, &err);
  INFO(err);
  REQUIRE(r);
  std::vector<uint16_t> pixels(size_t(g.width) * size_t(g.height) * 4, 0xABCD);
  REQUIRE(r->render(g.view(), lights, {pixels.data(), g.width, g.height, 0}, stats, &err));
  return pixels;
}

}  // namespace

TEST_CASE("buildCatalog builds a key list and both übershaders into a catalog whose frames equal the übershader's", "[api]") {
  // A scene file written by the project and read back through the public API.
  const std::string dir = tileshade::test::scratchDir("catalog_build_scene");
  const tileshade::Scene scene = tileshade::makeDefaultScene({136, 72, 120, 7});
  std::string err;
  REQUIRE(tileshade::writeGBufferExr(dir + "/gbuffer.exr", scene.gbuffer, &err));
  REQUIRE(tileshade::writeLightsJson(dir + "/lights.json", scene.lights, &err));
  api::GBufferImage g;
  std::vector<api::Light> lights;
  REQUIRE(api::readGBufferExr(dir + "/gbuffer.exr", &g, &err));
  REQUIRE(api::readLightsJson(dir + "/lights.json", &lights, &err));

  // The scene's most frequent subtile key, from the runtime's own statistics of an übershader frame.
  tileshade::RenderOptions ro;
  ro.workers = 2;
  auto runtime = tileshade::FrameRenderer::create(ro, &err);
  REQUIRE(runtime);
  tileshade::HdrImage image;
  tileshade::FrameStats fs;
  REQUIRE(runtime->render(scene.gbuffer, scene.lights, &image, &fs, &err));
  uint32_t top = 0;
  uint64_t top_count = 0;
  for (const auto& [bits, count] : fs.subtiles_per_key)
    if (count > top_count) top = bits, top_count = count;
  REQUIRE(top_count > 0);
  const std::vector<std::string> keys = {tileshade::keyToNames(tileshade::PermutationKey{top}), "uber"};
  api::Catalog catalog;
  api::CatalogBuildReport report;
  INFO(err);
  REQUIRE(api::buildCatalog(keys, options("catalog_build"), &catalog, &report, &err));
  CHECK(report.blobs == 3);  // the key and the übershaders of the two specular modes, one ISA
  CHECK(catalog.blobCount() == 3);
  CHECK(catalog.refusals().empty());

  api::RenderStatistics perm_stats, uber_stats;
  const auto perm = renderWith(api::KernelMode::Permutations, catalog, g, lights, &perm_stats);
  const auto uber = renderWith(api::KernelMode::Ubershader, api::Catalog(), g, lights, &uber_stats);
  CHECK(perm == uber);
  CHECK(perm_stats.kernel_calls == uber_stats.kernel_calls);
  CHECK(perm_stats.kernel_calls_permutation >= top_count);  // the built key served its subtiles
}

TEST_CASE("buildCatalog refuses an unknown feature name, naming it, and builds nothing", "[api]") {
  api::CatalogBuildOptions o = options("catalog_build_bad");
  api::Catalog catalog;
  std::string err;
  CHECK_FALSE(api::buildCatalog({"MatStandard|NoSuchFeature"}, o, &catalog, nullptr, &err));
  CHECK(err.find("NoSuchFeature") != std::string::npos);
  CHECK(catalog.blobCount() == 0);
  CHECK(std::filesystem::is_empty(o.out_dir));
}

TEST_CASE("buildCatalog into a reused directory removes the blobs of an earlier, larger key list and no other file", "[api]") {
  // Two keys the tree's embedded catalog was built from (in the content cache: nothing compiles).
  const std::string a = "MatStandard|LightPoint|DiffuseOnlyLights|ClipPlanes";
  const std::string b = "MatStandard|LightPoint|LightLine|DiffuseOnlyLights|ClipPlanes";
  api::CatalogBuildOptions o = options("catalog_build_reuse");
  api::Catalog first, second;
  api::CatalogBuildReport report;
  std::string err;
  INFO(err);
  REQUIRE(api::buildCatalog({a, b}, o, &first, &report, &err));
  CHECK(first.blobCount() == 4);  // a, b and the two übershaders, one ISA
  CHECK(report.stale_removed == 0);
  namespace fs = std::filesystem;
  std::string stem_b;  // b's blob file, found by its key's id
  const std::optional<tileshade::PermutationKey> kb = tileshade::parseKey(b, &err);
  REQUIRE(kb);
  for (const auto& e : fs::directory_iterator(o.out_dir))
    if (e.path().extension() == ".bin" && e.path().stem().string().rfind(tileshade::keyToId(*kb) + ".", 0) == 0)
      stem_b = e.path().stem().string();
  REQUIRE_FALSE(stem_b.empty());
  REQUIRE(tileshade::writeBytesAtomically(o.out_dir + "/notes.bin.txt", "mine", &err));

  REQUIRE(api::buildCatalog({a}, o, &second, &report, &err));
  CHECK(second.blobCount() == 3);
  CHECK(second.refusals().empty());  // b's blob is gone, not refused as unlisted
  CHECK(report.stale_removed == 1);
  for (const char* ext : {".bin", ".h", ".o", ".json"}) CHECK_FALSE(fs::exists(o.out_dir + "/" + stem_b + ext));
  CHECK(fs::exists(o.out_dir + "/notes.bin.txt"));  // not a blob: untouched
}
