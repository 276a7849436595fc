// tests/test_api_modes.cpp — the public renderer's Reference mode, its recording, caller-numbered
// catalog generations and Catalog::keyBits (what `tileshade render` and `watch` use of the API).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"
#include "reference/reference_shader.h"
#include "scene/default_scene.h"
#include "tests/support/public_views.h"
#include "tileshade/tileshade.h"

namespace api = tileshade::api;
using tileshade::test::publicLights;
using tileshade::test::publicView;

namespace {

const tileshade::Scene& smallScene() {
  static const tileshade::Scene scene = tileshade::makeDefaultScene({136, 72, 120, 7});
  return scene;
}

std::unique_ptr<api::Renderer> create(const api::RendererOptions& o, const api::Catalog& catalog) {
  std::string err;
  auto r = api::Renderer::create(o, catalog, &err);
  INFO(err);
  REQUIRE(r);
  return r;
}

std::vector<uint16_t> renderFrame(api::Renderer& r, api::RenderStatistics* stats = nullptr) {
  const tileshade::Scene& s = smallScene();
  std::vector<uint16_t> pixels(s.gbuffer.pixelCount() * 4, 0xABCD);
  std::string err;
  INFO(err);
  REQUIRE(r.render(publicView(s.gbuffer), publicLights(s.lights), {pixels.data(), s.gbuffer.width, s.gbuffer.height, 0},
                   stats, &err));
  return pixels;
}

}  // namespace

TEST_CASE("a Reference renderer writes the scalar reference shader's bits and its counts, in both specular modes", "[api]") {
  const tileshade::Scene& s = smallScene();
  uint64_t sky = 0;  // counted here from the depth plane
  for (uint32_t z : s.gbuffer.z) sky += z >= tileshade::kSkyThreshold;
  for (api::Specular spec : {api::Specular::Exact, api::Specular::SphericalGaussian}) {
    tileshade::ReferenceOptions ro;
    ro.specular = spec == api::Specular::Exact ? tileshade::SpecularModel::Exact
                                               : tileshade::SpecularModel::SphericalGaussian;
    ro.workers = 2;
    tileshade::HdrImage expected;
    tileshade::ReferenceStats rs;
    std::string err;
    REQUIRE(tileshade::renderReference(s.gbuffer, s.lights, ro, &expected, &rs, &err));
    api::RendererOptions o;
    o.kernels = api::KernelMode::Reference;
    o.specular = spec;
    o.workers = 2;
    auto r = create(o, api::Catalog());
    api::RenderStatistics stats;
    CHECK(renderFrame(*r, &stats) == expected.rgba);
    CHECK(stats.sky_pixels == sky);
    CHECK(stats.lit_light_pixels == rs.lit_light_pixels);
    CHECK(stats.workers == 2);
    const nlohmann::json j = nlohmann::json::parse(r->statisticsJson());
    CHECK(j["work"]["sky_pixels"] == sky);
    CHECK(j["work"]["lit_light_pixels"] == rs.lit_light_pixels);
    CHECK(std::string(r->isa()).empty());
  }
}

TEST_CASE("a Reference renderer reads strided views and writes only inside the output view", "[api]") {
  const tileshade::Scene& s = smallScene();
  const int w = s.gbuffer.width, h = s.gbuffer.height;
  api::RendererOptions o;
  o.kernels = api::KernelMode::Reference;
  auto r = create(o, api::Catalog());
  const std::vector<uint16_t> packed = renderFrame(*r);
  const size_t gstride = size_t(w) + 7, ostride = size_t(w) + 2;
  const auto strided_g = tileshade::test::withRowStride(publicView(s.gbuffer), gstride, 0xFFFFFFFFu);
  const api::GBufferView& strided = strided_g.view;
  std::vector<uint16_t> out(ostride * size_t(h) * 4, 0x7777);
  std::string err;
  REQUIRE(r->render(strided, publicLights(s.lights), {out.data(), w, h, ostride}, nullptr, &err));
  for (int y = 0; y < h; ++y) {
    const uint16_t* row = &out[size_t(y) * ostride * 4];
    REQUIRE(std::memcmp(row, &packed[size_t(y) * size_t(w) * 4], size_t(w) * 8) == 0);
    for (size_t i = size_t(w) * 4; i < ostride * 4; ++i) REQUIRE(row[i] == 0x7777);
  }
}

TEST_CASE("recording is refused in Reference mode and a Reference renderer takes no catalog", "[api]") {
  api::RendererOptions o;
  o.kernels = api::KernelMode::Reference;
  o.record = true;
  std::string err;
  CHECK_FALSE(api::Renderer::create(o, api::Catalog(), &err));
  CHECK(err.find("record") != std::string::npos);
  o.record = false;
  auto r = create(o, api::Catalog());
  CHECK_FALSE(r->setCatalog(api::Catalog::embedded(), &err));
  CHECK(err.find("Reference") != std::string::npos);
}

TEST_CASE("a recording renderer writes the same bits and records every tile and subtile of the frame", "[api]") {
  const tileshade::Scene& s = smallScene();
  api::RendererOptions plain;
  plain.workers = 2;
  auto unrecorded = create(plain, api::Catalog::embedded());
  const std::vector<uint16_t> expected = renderFrame(*unrecorded);
  CHECK(unrecorded->recording().empty());

  api::RendererOptions o = plain;
  o.record = true;
  o.recording.pixel_lights = true;
  auto r = create(o, api::Catalog::embedded());
  CHECK(r->recording().empty());  // before the first frame
  api::RenderStatistics stats;
  CHECK(renderFrame(*r, &stats) == expected);
  const api::FrameRecording& rec = r->recording();
  REQUIRE_FALSE(rec.empty());
  CHECK(rec.width() == s.gbuffer.width);
  CHECK(rec.tilesX() == 3);  // 136 / 64 rounded up
  CHECK(rec.tilesY() == 2);
  CHECK(rec.tiles().size() == stats.tiles);
  CHECK(rec.subtiles().size() == 8 * stats.tiles);
  CHECK(rec.pixelLights().size() == s.gbuffer.pixelCount());
  // The shaded subtiles per key are the renderer's own per-key counts.
  std::map<uint32_t, uint64_t> per_key;
  for (const api::SubtileRecord& sr : rec.subtiles())
    if (sr.passes) ++per_key[sr.key];
  const std::vector<std::pair<uint32_t, uint64_t>> counted = r->subtilesPerKey();
  CHECK(std::map<uint32_t, uint64_t>(counted.begin(), counted.end()) == per_key);
  CHECK(per_key.size() == stats.distinct_keys);
  // Every kernel that ran came from the catalog, so its size is known.
  for (const api::SubtileRecord& sr : rec.subtiles())
    if (sr.passes) REQUIRE(rec.kernelBytes(sr.run_key) > 0);
  CHECK(rec.kernelBytes(0xFFFFFFFFu) == -1);  // not a key of the catalog
}

TEST_CASE("setCatalog with a generation number: the next frame reports that generation", "[api]") {
  api::RendererOptions o;
  o.workers = 1;
  auto r = create(o, api::Catalog::embedded());
  api::RenderStatistics stats;
  renderFrame(*r, &stats);
  CHECK(stats.catalog_generation == 0);
  std::string err;
  REQUIRE(r->setCatalog(api::Catalog::embedded(), 42, &err));
  renderFrame(*r, &stats);
  CHECK(stats.catalog_generation == 42);
  CHECK(nlohmann::json::parse(r->statisticsJson())["catalog_generation"] == 42);
}

TEST_CASE("Catalog::keyBits lists each ISA's keys, the übershader's among them, and nothing for an unknown ISA", "[api]") {
  const api::Catalog c = api::Catalog::embedded();
  size_t total = 0;
  for (tileshade::KernelIsa isa : tileshade::kernelIsasByPreference()) {
    const std::vector<uint32_t> keys = c.keyBits(tileshade::isaName(isa));
    total += keys.size();
    const uint32_t uber = tileshade::uberKey(tileshade::PermutationKey{}).bits;
    CHECK(std::find(keys.begin(), keys.end(), uber) != keys.end());
  }
  CHECK(total == c.blobCount());
  CHECK(c.keyBits("nope").empty());
}
