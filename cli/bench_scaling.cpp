// cli/bench_scaling.cpp — the scaling table: how frame time, the fixed phases and culling grow with
// lights and resolution (the default scene generated per cell, rendered by the uber pipeline).
#include "cli/bench_scaling.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "cli/bench_baselines.h"
#include "overlay_runtime/frame_renderer.h"
#include "scene/default_scene.h"
#include "scene/worker_count.h"

namespace tileshade::cli {

bool runScalingBench(long long frames, long long max_pixels, long long max_lights, std::string* err) {
  struct Res {
    const char* name;
    int w, h;
  };
  const Res resolutions[] = {{"360p", 640, 360}, {"720p", 1280, 720}, {"1080p", 1920, 1080}, {"4K", 3840, 2160}};
  const int light_counts[] = {256, 1024, 4096, 16384, 65536};
  RenderOptions no_bins;
  no_bins.light_bins = false;
  auto renderer = FrameRenderer::create(RenderOptions{}, err);
  auto unbinned = FrameRenderer::create(no_bins, err);
  if (!renderer || !unbinned) return false;
  std::printf("\nscaling (uber, %d workers, %lld frames per cell after a warm-up; default scene per cell)\n",
              workerCount(0), frames);
  std::printf("%-6s %7s %10s %18s %7s %7s %9s %9s %9s %9s %11s %8s\n", "res", "lights", "median ms", "p25..p75 ms",
              "cull %", "fixed %", "ns/lp/c", "shade ns", "tile lts", "sub lts", "no-bins ms", "bins x");
  for (const Res& r : resolutions) {
    if (max_pixels > 0 && (long long)r.w * r.h > max_pixels) continue;
    for (int n : light_counts) {
      if (max_lights > 0 && n > max_lights) continue;
      const Scene scene = makeDefaultScene(DefaultSceneParams{r.w, r.h, n, 1});
      HdrImage img;
      FrameStats fs;
      std::vector<double> ms, ms_unbinned;
      FrameStats sum, fs_unbinned;
      for (long long f = 0; f <= frames; ++f) {  // interleaved: binned, then unbinned
        if (!renderer->render(scene.gbuffer, scene.lights, &img, &fs, err)) return false;
        if (f > 0) ms.push_back(fs.frame_seconds * 1e3), sum.add(fs);
        if (!unbinned->render(scene.gbuffer, scene.lights, &img, &fs_unbinned, err)) return false;
        if (f > 0) ms_unbinned.push_back(fs_unbinned.frame_seconds * 1e3);
      }
      const Spread s = spreadOf(ms);
      const double cull = double(sum.cull_tile_ns + sum.cull_subtile_ns);
      const double fixed = double(sum.fixedPhaseNs());
      const double phases = double(sum.phaseNs());
      const double lit = double(std::max<uint64_t>(1, fs.lit_light_pixels));
      const double tiles = double(std::max<uint64_t>(1, fs.tiles - fs.tiles_all_sky));
      const double subtiles = double(std::max<uint64_t>(1, fs.subtiles));
      const double unbinned_ms = spreadOf(ms_unbinned).median;
      std::printf("%-6s %7d %10.2f %8.2f..%-9.2f %6.1f%% %6.1f%% %9.3f %9.3f %9.1f %9.1f %11.2f %7.2fx\n", r.name, n,
                  s.median, s.p25,
                  s.p75, phases > 0 ? 100.0 * cull / phases : 0.0, phases > 0 ? 100.0 * fixed / phases : 0.0,
                  s.median * 1e6 * fs.workers / lit, double(sum.shade_ns) / double(frames) / lit,
                  double(fs.tile_light_refs) / tiles, double(fs.subtile_light_refs) / subtiles, unbinned_ms,
                  unbinned_ms / s.median);
      std::fflush(stdout);
    }
  }
  std::printf("cull %%: tile + subtile culling of the summed phase time; fixed %%: every phase but shading\n"
              "(culling, DMA in/out, scan, the light copy); ns/lp/c: median frame x workers per lit light-pixel;\n"
              "shade ns: kernel time per lit light-pixel;\n"
              "tile lts / sub lts: mean lights per non-sky tile / per shaded subtile after culling; no-bins ms:\n"
              "the same cell without the per-frame light bins (RenderOptions::light_bins off), interleaved.\n");
  return true;
}

}  // namespace tileshade::cli
