// tests/test_catalog_generations.cpp — FrameRenderer::setCatalog: generations published from
// another thread are adopted between frames (never mixed within one), perm stays bit-identical
// to uber across swaps, and a replaced catalog is freed once the renderer drops it.
#include <catch2/catch.hpp>

#include <atomic>
#include <thread>

#include "tests/perm_test_support.h"
#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::test;
using tileshade::pipeline::defaultScene;

namespace {

KernelIsa testIsa() { return cpuSupports(KernelIsa::Avx512) ? KernelIsa::Avx512 : KernelIsa::Avx2; }

std::shared_ptr<const Catalog> uberOnlyCatalog() {
  static const std::string dir = buildCatalogDir("generations_uber_only", {}, testIsa());
  return loadCatalog(dir);
}

std::shared_ptr<const Catalog> keyedCatalog() {
  static const std::string dir = [] {
    const Scene& s = defaultScene(320, 180);
    return buildCatalogDir("generations_keyed", topKeys(s.gbuffer, s.lights, 8), testIsa());
  }();
  return loadCatalog(dir);
}

RenderOptions permWith(std::shared_ptr<const Catalog> c) {
  RenderOptions o;
  o.mode = RenderMode::Perm;
  o.catalog = std::move(c);
  o.workers = 2;
  return o;
}

}  // namespace

TEST_CASE("catalog generations published by another thread switch between frames, never within one", "[perm]") {
  const Scene& s = defaultScene(320, 180);
  const auto uber_only = uberOnlyCatalog(), keyed = keyedCatalog();
  const HdrImage uber = renderWith(s.gbuffer, s.lights, RenderOptions{});
  // What a whole frame of each catalog runs on permutations (computed by renderers that never swap).
  FrameStats keyed_alone, uber_alone;
  renderWith(s.gbuffer, s.lights, permWith(keyed), &keyed_alone);
  renderWith(s.gbuffer, s.lights, permWith(uber_only), &uber_alone);
  REQUIRE(keyed_alone.calls_permutation > 0);
  REQUIRE(uber_alone.calls_permutation == 0);

  std::string err;
  auto renderer = FrameRenderer::create(permWith(uber_only), &err);
  REQUIRE(renderer);
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> published{0};
  // Odd generations are the keyed catalog, even ones the übershader-only catalog.
  std::thread publisher([&] {
    for (uint64_t g = 1; !stop.load(); ++g) {
      std::string e;
      if (!renderer->setCatalog(g % 2 ? keyed : uber_only, g, &e)) break;
      published.store(g);
      std::this_thread::sleep_for(std::chrono::microseconds(300 + 700 * (g % 3)));
    }
  });
  uint64_t last = 0;
  int keyed_frames = 0, uber_frames = 0;
  for (int f = 0; f < 40 || keyed_frames == 0 || uber_frames == 0; ++f) {
    HdrImage img;
    FrameStats fs;
    REQUIRE(renderer->render(s.gbuffer, s.lights, &img, &fs, &err));
    INFO("frame " << f << " generation " << fs.catalog_generation);
    CHECK(fs.catalog_generation >= last);
    last = fs.catalog_generation;
    const FrameStats& expected = fs.catalog_generation % 2 ? keyed_alone : uber_alone;
    CHECK(fs.calls_permutation == expected.calls_permutation);
    CHECK(fs.calls_uber == expected.calls_uber);
    CHECK(fs.calls_permutation + fs.calls_uber == fs.kernel_calls);
    CHECK(differingWords(img, uber) == 0);
    (fs.catalog_generation % 2 ? keyed_frames : uber_frames) += 1;
    if (f > 400) break;
  }
  stop.store(true);
  publisher.join();
  CHECK(published.load() > 2);
  CHECK(keyed_frames > 0);
  CHECK(uber_frames > 0);
}

TEST_CASE("a replaced catalog generation is freed once the renderer's next frame drops it", "[perm]") {
  const Scene& s = defaultScene(96, 64);
  std::weak_ptr<const Catalog> first;
  std::string err;
  std::unique_ptr<FrameRenderer> renderer;
  {
    auto c = uberOnlyCatalog();
    first = c;
    renderer = FrameRenderer::create(permWith(c), &err);
    REQUIRE(renderer);
  }
  HdrImage img;
  FrameStats fs;
  REQUIRE(renderer->render(s.gbuffer, s.lights, &img, &fs, &err));
  CHECK_FALSE(first.expired());  // generation 0 in use
  REQUIRE(renderer->setCatalog(keyedCatalog(), 7, &err));
  CHECK_FALSE(first.expired());  // published, not yet adopted: the running frame may still use it
  REQUIRE(renderer->render(s.gbuffer, s.lights, &img, &fs, &err));
  CHECK(fs.catalog_generation == 7);
  CHECK(first.expired());
}

TEST_CASE("setCatalog refuses a catalog without the übershader, and uber mode, changing nothing", "[perm]") {
  const Scene& s = defaultScene(96, 64);
  std::string err;
  auto renderer = FrameRenderer::create(permWith(uberOnlyCatalog()), &err);
  REQUIRE(renderer);
  CHECK_FALSE(renderer->setCatalog(std::make_shared<Catalog>(), 3, &err));
  CHECK(err.find("no übershader") != std::string::npos);
  HdrImage img;
  FrameStats fs;
  REQUIRE(renderer->render(s.gbuffer, s.lights, &img, &fs, &err));
  CHECK(fs.catalog_generation == 0);
  auto uber = FrameRenderer::create(RenderOptions{}, &err);
  REQUIRE(uber);
  err.clear();
  CHECK_FALSE(uber->setCatalog(uberOnlyCatalog(), 1, &err));
  CHECK(err.find("--mode perm") != std::string::npos);
}
