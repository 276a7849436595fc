// examples/build_catalog/main.cpp — builds a catalog from a key list at run time through tileshade's
// public API (tileshade::build), renders a G-buffer EXR and a lights JSON with it in Permutations
// mode, and writes the frame as an EXR.
//
//   build_catalog GBUFFER.exr LIGHTS.json OUT.exr CATALOG_DIR CACHE_DIR KEY...
#include <cstdio>
#include <string>
#include <vector>

#include "tileshade/catalog_build.h"
#include "tileshade/tileshade.h"

namespace ts = tileshade::api;

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "usage: build_catalog GBUFFER.exr LIGHTS.json OUT.exr CATALOG_DIR CACHE_DIR KEY...\n");
    return 2;
  }
  std::string error;
  ts::GBufferImage gbuffer;
  std::vector<ts::Light> lights;
  if (!ts::readGBufferExr(argv[1], &gbuffer, &error) || !ts::readLightsJson(argv[2], &lights, &error)) {
    std::fprintf(stderr, "build_catalog: %s\n", error.c_str());
    return 1;
  }

  ts::CatalogBuildOptions build;
  build.out_dir = argv[4];
  build.cache_dir = argv[5];
  build.shader_root = TILESHADE_SHADER_ROOT;
  build.isas = {"best"};  // the CPU's own: what this process renders with
  build.jobs = 2;
  const std::vector<std::string> keys(argv + 6, argv + argc);
  ts::Catalog catalog;
  ts::CatalogBuildReport report;
  if (!ts::buildCatalog(keys, build, &catalog, &report, &error)) {
    std::fprintf(stderr, "build_catalog: %s\n", error.c_str());
    return 1;
  }

  std::unique_ptr<ts::Renderer> renderer = ts::Renderer::create(ts::RendererOptions{}, catalog, &error);
  std::vector<uint16_t> pixels(size_t(gbuffer.width) * size_t(gbuffer.height) * 4);
  const ts::OutputView output{pixels.data(), gbuffer.width, gbuffer.height, 0};
  ts::RenderStatistics stats;
  if (!renderer || !renderer->render(gbuffer.view(), lights, output, &stats, &error) ||
      !ts::writeImageExr(argv[3], pixels.data(), gbuffer.width, gbuffer.height, &error)) {
    std::fprintf(stderr, "build_catalog: %s\n", error.c_str());
    return 1;
  }
  std::printf("built %zu blobs (%zu from the cache) in %.2f s; wrote %s (%llu kernel calls: %llu permutation, "
              "%llu ubershader)\n",
              report.blobs, report.from_cache, report.seconds, argv[3], (unsigned long long)stats.kernel_calls,
              (unsigned long long)stats.kernel_calls_permutation, (unsigned long long)stats.kernel_calls_ubershader);
  return 0;
}
