// cli/bench_scenes.cpp — several scenes measured interleaved in one run and printed side by side.
#include "cli/bench_scenes.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli/bench_measure.h"
#include "scene/default_scene.h"

namespace tileshade::cli {

namespace {

bool loadNamedScene(const std::string& name, Scene* scene, std::string* err) {
  if (name == "default") {
    *scene = makeDefaultScene(DefaultSceneParams{});
    return true;
  }
  if (!std::filesystem::is_directory(name)) {
    *err = "--compare-scenes: '" + name + "' is neither 'default' nor a directory with gbuffer.exr + lights.json";
    return false;
  }
  const std::string dir = (std::filesystem::path(name) / "").string();
  return readGBufferExr(dir + "gbuffer.exr", &scene->gbuffer, err) && readLightsJson(dir + "lights.json", &scene->lights, err);
}

}  // namespace

bool runSceneComparison(const std::string& list, std::shared_ptr<const Catalog> catalog, long long frames, std::string* err) {
  std::vector<std::string> names;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) names.push_back(item);
  if (names.empty()) {
    *err = "--compare-scenes: no scene named";
    return false;
  }
  std::vector<Scene> scenes(names.size());
  for (size_t i = 0; i < names.size(); ++i)
    if (!loadNamedScene(names[i], &scenes[i], err)) return false;
  std::vector<BenchConfig> configs;
  for (size_t i = 0; i < scenes.size(); ++i) {
    BenchConfig c;
    c.name = names[i];
    c.scene = &scenes[i];
    c.options.mode = RenderMode::Uber;
    configs.push_back(c);
    if (catalog) {
      c.options.mode = RenderMode::Perm;
      c.options.catalog = catalog;
      configs.push_back(c);
    }
  }
  std::vector<BenchResult> results;
  if (!measureInterleaved(configs, frames, &results, err)) return false;
  std::printf("\n%-28s %9s %10s %10s %9s %12s %9s %7s %6s %9s %8s %7s\n", "scene (side by side)", "size", "lights",
              "uber ms", "perm ms", "lit lt-px", "ns/lp/c", "cull %", "keys", "hit %", "pairs/q", "spec %");
  const size_t per_scene = catalog ? 2 : 1;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const BenchResult& u = results[i * per_scene];
    if (!u.ok()) {
      std::printf("%-28s skipped: %s\n", names[i].c_str(), u.skipped.c_str());
      continue;
    }
    const FrameStats& fs = u.steady;
    const double phases = double(fs.phaseNs());
    const double cull = phases > 0 ? 100.0 * double(fs.cull_tile_ns + fs.cull_subtile_ns) / phases : 0;
    const double lit = double(std::max<uint64_t>(1, fs.lit_light_pixels));
    // The light loop's mix: shaded (light, quad) pairs per shaded quad, and the share of them that
    // evaluated the specular lobe (a specular pair costs several diffuse ones: bench --baselines-only).
    const double shaded = double(fs.light_quads_tested - fs.light_quads_att_skipped);
    const double pairs_per_quad = shaded / double(std::max<uint64_t>(1, fs.quads_shaded));
    const double spec = 100.0 * double(fs.light_quads_specular) / std::max(1.0, shaded);
    char perm_ms[16] = "-", hit[16] = "-";
    if (catalog && results[i * 2 + 1].ok()) {
      std::snprintf(perm_ms, sizeof perm_ms, "%.2f", results[i * 2 + 1].medianMs());
      std::snprintf(hit, sizeof hit, "%.1f%%", hitRatePercent(results[i * 2 + 1].steady.overlay));
    }
    const std::string size = std::to_string(scenes[i].gbuffer.width) + "x" + std::to_string(scenes[i].gbuffer.height);
    std::printf("%-28s %9s %10zu %10.2f %9s %12llu %9.3f %6.1f%% %6zu %9s %8.1f %6.1f%%\n", names[i].c_str(),
                size.c_str(), scenes[i].lights.lights.size(), u.medianMs(), perm_ms,
                (unsigned long long)fs.lit_light_pixels, u.medianMs() * 1e6 * fs.workers / lit, cull,
                fs.subtiles_per_key.size(), hit, pairs_per_quad, spec);
  }
  std::printf(
      "Each scene's uber%s frames interleaved with the others', medians of %lld. ns/lp/c: uber frame time x\n"
      "workers per lit light-pixel; cull %%: tile + subtile culling share of uber's phase time; keys:\n"
      "distinct canonical keys of the frame; hit %%: perm's overlay-cache hit rate on the last frame;\n"
      "pairs/q: (light, quad) pairs shaded per shaded quad; spec %%: their share that evaluated the specular\n"
      "lobe (uber, last frame).\n",
      catalog ? " and perm" : "", frames);
  return true;
}

}  // namespace tileshade::cli
