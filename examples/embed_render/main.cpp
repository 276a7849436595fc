// examples/embed_render/main.cpp — renders a G-buffer EXR and a lights JSON through tileshade's
// public API (the embedded catalog, Permutations mode) and writes the frame as an EXR.
//
//   embed_render GBUFFER.exr LIGHTS.json OUT.exr [--ubershader]
#include <cstdio>
#include <string>
#include <vector>

#include "tileshade/tileshade.h"

namespace ts = tileshade::api;

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5 || (argc == 5 && std::string(argv[4]) != "--ubershader")) {
    std::fprintf(stderr, "usage: embed_render GBUFFER.exr LIGHTS.json OUT.exr [--ubershader]\n");
    return 2;
  }
  std::string error;
  ts::GBufferImage gbuffer;
  std::vector<ts::Light> lights;
  if (!ts::readGBufferExr(argv[1], &gbuffer, &error) || !ts::readLightsJson(argv[2], &lights, &error)) {
    std::fprintf(stderr, "embed_render: %s\n", error.c_str());
    return 1;
  }

  ts::RendererOptions options;
  if (argc == 5) options.kernels = ts::KernelMode::Ubershader;
  const ts::Catalog catalog = ts::Catalog::embedded();
  std::unique_ptr<ts::Renderer> renderer = ts::Renderer::create(options, catalog, &error);
  if (!renderer) {
    std::fprintf(stderr, "embed_render: %s\n", error.c_str());
    return 1;
  }

  std::vector<uint16_t> pixels(size_t(gbuffer.width) * size_t(gbuffer.height) * 4);
  const ts::OutputView output{pixels.data(), gbuffer.width, gbuffer.height, 0};
  ts::RenderStatistics stats;
  if (!renderer->render(gbuffer.view(), lights, output, &stats, &error) ||
      !ts::writeImageExr(argv[3], pixels.data(), gbuffer.width, gbuffer.height, &error)) {
    std::fprintf(stderr, "embed_render: %s\n", error.c_str());
    return 1;
  }
  std::printf("wrote %s (%dx%d, %zu blobs embedded, %s, %d workers, %.2f ms, %llu kernel calls: %llu permutation, "
              "%llu ubershader)\n",
              argv[3], gbuffer.width, gbuffer.height, catalog.blobCount(), stats.isa, stats.workers,
              stats.frame_seconds * 1e3, (unsigned long long)stats.kernel_calls,
              (unsigned long long)stats.kernel_calls_permutation, (unsigned long long)stats.kernel_calls_ubershader);
  return 0;
}
