// cli/report_data.cpp — gathers what the report shows from the recording and the statistics.
#include "cli/report_data.h"

#include <map>

#include "cli/debug_views.h"
#include "cli/png_image.h"
#include "permutations/permutation_key.h"

namespace tileshade::cli {

namespace {

struct KeyUse {
  uint64_t subtiles = 0, cost_ns = 0, shade_ns = 0, hits = 0, misses = 0, too_large = 0;
  uint64_t resolution[5] = {0, 0, 0, 0, 0};
  std::map<uint32_t, uint64_t> run_keys;
};

std::string base64Of(const void* data, size_t bytes) {
  const auto* p = static_cast<const uint8_t*>(data);
  return base64(std::vector<uint8_t>(p, p + bytes));
}

/// The frame's facts, its picture and the legends (heat stops, resolutions, cull stages).
void addMeta(const RecordedFrame& f, nlohmann::json& d) {
  const api::FrameRecording& rec = *f.recorder;
  const api::RenderStatistics& st = *f.stats;
  d["meta"] = {{"label", f.label}, {"mode", f.mode_name}, {"width", rec.width()}, {"height", rec.height()},
               {"tiles_x", rec.tilesX()}, {"tiles_y", rec.tilesY()}, {"workers", rec.workers()},
               {"frame_ms", st.frame_seconds * 1e3}, {"isa", st.isa}, {"lights_in_file", st.lights_in_list},
               {"validated", rec.options().validate_culling}};
  std::vector<uint8_t> png;
  std::string err;
  if (encodePngRgba(tonemapped(*f.image), &png, &err)) d["frame_png"] = base64(png);
  if (!rec.pixelLights().empty())
    d["pixel_lights"] = base64Of(rec.pixelLights().data(), rec.pixelLights().size() * sizeof(uint16_t));
  d["heat_stops"] = heatStops();
  nlohmann::json rescol = nlohmann::json::array();
  for (int r = 0; r <= 4; ++r) {
    uint8_t c[3];
    resolutionColour(api::RecordedResolution(r), c);
    rescol.push_back({{"name", api::resolutionName(api::RecordedResolution(r))}, {"colour", hexColour(c)}});
  }
  d["resolutions"] = rescol;
  d["stages"] = nlohmann::json::array();
  for (int s = 0; s < api::kCullStages; ++s) d["stages"].push_back(api::cullStageName(s));

}

/// The keys, most used first (subtiles refer to them by index): use, cost, cache and resolution.
void addKeys(const RecordedFrame& f, const KeyPalette& palette, nlohmann::json& d) {
  const api::FrameRecording& rec = *f.recorder;
  std::map<uint32_t, KeyUse> use;
  uint64_t total_subtiles = 0, total_shade = 0;
  for (const api::SubtileRecord& s : rec.subtiles()) {
    if (!s.passes) continue;
    KeyUse& u = use[s.key];
    ++u.subtiles;
    ++total_subtiles;
    u.cost_ns += uint64_t(s.cull_ns) + s.shade_ns;
    u.shade_ns += s.shade_ns;
    total_shade += s.shade_ns;
    u.hits += s.cache == api::CacheEvent::Hit;
    u.misses += s.cache == api::CacheEvent::Miss;
    u.too_large += s.cache == api::CacheEvent::TooLarge;
    ++u.resolution[std::min<size_t>(size_t(s.resolution), 4)];
    ++u.run_keys[s.run_key];
  }
  auto blobBytes = [&](uint32_t bits) { return rec.kernelBytes(bits); };
  nlohmann::json keys = nlohmann::json::array();
  for (size_t i = 0; i < palette.keys.size(); ++i) {
    const uint32_t bits = palette.keys[i];
    const KeyUse& u = use[bits];
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& [rk, n] : u.run_keys)
      runs.push_back({{"id", keyToId(PermutationKey{rk})}, {"features", keyToNames(PermutationKey{rk})}, {"subtiles", n},
                      {"blob_bytes", blobBytes(rk)}});
    keys.push_back({{"id", keyToId(PermutationKey{bits})}, {"bits", bits}, {"features", keyToNames(PermutationKey{bits})},
                    {"colour", hexColour(palette.colours[i].data())}, {"subtiles", u.subtiles},
                    {"share", total_subtiles ? double(u.subtiles) / double(total_subtiles) : 0.0},
                    {"shade_share", total_shade ? double(u.shade_ns) / double(total_shade) : 0.0},
                    {"cost_ns", u.cost_ns}, {"blob_bytes", blobBytes(bits)}, {"hits", u.hits}, {"misses", u.misses},
                    {"too_large", u.too_large},
                    {"resolved", {{"exact", u.resolution[1]}, {"superset", u.resolution[2]},
                                  {"resident", u.resolution[3]}, {"uber", u.resolution[4]}}},
                    {"ran", runs}});
  }
  d["keys"] = keys;

}

/// One column per subtile field (tile-major, 8 per tile) and the keys the subtiles ran.
void addSubtileColumns(const api::FrameRecording& rec, const KeyPalette& palette, nlohmann::json& d) {
  std::map<uint32_t, int> run_index;
  nlohmann::json run_keys = nlohmann::json::array();
  nlohmann::json col_key, col_run, col_res, col_cache, col_ev, col_passes, col_cull, col_shade, col_quads, col_sky,
      col_litq, col_tested, col_litpx, col_spec, col_lobe, col_err, col_inside;
  nlohmann::json col_lights = nlohmann::json::array();
  for (int s = 0; s < api::kCullStages; ++s) col_lights.push_back(nlohmann::json::array());
  for (const api::SubtileRecord& s : rec.subtiles()) {
    col_key.push_back(s.passes ? palette.indexOf(s.key) : -1);
    int ri = -1;
    if (s.passes) {
      auto it = run_index.find(s.run_key);
      if (it == run_index.end()) {
        it = run_index.emplace(s.run_key, int(run_keys.size())).first;
        run_keys.push_back({{"id", keyToId(PermutationKey{s.run_key})}, {"features", keyToNames(PermutationKey{s.run_key})}});
      }
      ri = it->second;
    }
    col_run.push_back(ri);
    col_res.push_back(int(s.resolution));
    col_cache.push_back(int(s.cache));
    col_ev.push_back(s.evictions);
    col_passes.push_back(s.passes);
    col_cull.push_back(s.cull_ns);
    col_shade.push_back(s.shade_ns);
    col_quads.push_back(s.quads_shaded);
    col_sky.push_back(s.quads_sky_skipped);
    col_litq.push_back(s.lit_light_quads);
    col_tested.push_back(s.light_quads_tested);
    col_litpx.push_back(s.lit_light_pixels);
    col_spec.push_back(s.specular_light_quads);
    col_lobe.push_back(s.lobe_skipped_light_quads);
    col_err.push_back(s.culling_errors);
    col_inside.push_back(s.inside);
    for (int k = 0; k < api::kCullStages; ++k) col_lights[size_t(k)].push_back(s.lights[k]);
  }
  d["run_keys"] = run_keys;
  d["subtiles"] = {{"key", col_key}, {"run", col_run}, {"resolution", col_res}, {"cache", col_cache},
                   {"evictions", col_ev}, {"passes", col_passes}, {"cull_ns", col_cull}, {"shade_ns", col_shade},
                   {"quads_shaded", col_quads}, {"quads_sky_skipped", col_sky}, {"lit_light_quads", col_litq},
                   {"light_quads_tested", col_tested}, {"lit_light_pixels", col_litpx},
                   {"specular_light_quads", col_spec}, {"lobe_skipped_light_quads", col_lobe}, {"culling_errors", col_err},
                   {"inside", col_inside}, {"lights", col_lights}};

}

/// Tiles (worker, times, phases), and the culling funnel per worker and in all.
void addTilesAndFunnel(const RecordedFrame& f, nlohmann::json& d) {
  const api::FrameRecording& rec = *f.recorder;
  const api::RenderStatistics& st = *f.stats;
  nlohmann::json tiles = nlohmann::json::array();
  std::vector<std::array<uint64_t, api::kCullStages + 1>> funnel(size_t(rec.workers()) + 1);
  for (int t = 0; t < int(rec.tiles().size()); ++t) {
    const api::TileRecord& r = rec.tile(t);
    nlohmann::json phases = nlohmann::json::array();
    for (int p = 0; p < api::kTilePhases; ++p) phases.push_back(r.phase_ns[p]);
    tiles.push_back({{"worker", r.worker}, {"start", r.start_ns}, {"end", r.end_ns}, {"lights", r.lights},
                     {"passes", r.passes}, {"all_sky", bool(r.all_sky)}, {"phases", phases}});
    if (r.worker < 0) continue;
    for (auto* row : {&funnel[size_t(r.worker)], &funnel.back()}) {
      (*row)[api::kStageTile] += r.lights;  // tile references: lights kept by the tile cull
      for (int s = 0; s < 8; ++s) {
        const api::SubtileRecord& sr = rec.subtile(t, s);
        for (int k = api::kStageBounds; k < api::kCullStages; ++k) (*row)[size_t(k)] += sr.lights[k];
        (*row)[api::kCullStages] += sr.lit_light_pixels;
      }
    }
  }
  d["tiles"] = tiles;
  d["phase_names"] = nlohmann::json::array();
  for (int p = 0; p < api::kTilePhases; ++p) d["phase_names"].push_back(api::tilePhaseName(p));
  nlohmann::json fun = nlohmann::json::array();
  for (size_t w = 0; w < funnel.size(); ++w) {
    const bool total = w + 1 == funnel.size();
    fun.push_back({{"worker", total ? "all" : std::to_string(w)},
                   {"lights_in_file", total ? st.lights_in_list : 0}, {"visible", total ? st.lights_visible : 0},
                   {"tile_refs", funnel[w][api::kStageTile]}, {"after_bounds", funnel[w][api::kStageBounds]},
                   {"after_clip_planes", funnel[w][api::kStageClipPlanes]}, {"after_stencil", funnel[w][api::kStageStencil]},
                   {"subtile_refs", funnel[w][api::kStageNormalCone]}, {"lit_pairs", funnel[w][api::kCullStages]}});
  }
  d["funnel"] = fun;
}

}  // namespace

nlohmann::json reportData(const RecordedFrame& f) {
  const api::FrameRecording& rec = *f.recorder;
  nlohmann::json d;
  addMeta(f, d);
  const KeyPalette palette = makeKeyPalette(rec);
  addKeys(f, palette, d);
  addSubtileColumns(rec, palette, d);
  addTilesAndFunnel(f, d);
  const nlohmann::json& stats = *f.stats_json;
  d["overlay"] = stats.contains("overlay_cache") ? stats["overlay_cache"] : nlohmann::json();
  nlohmann::json errors = nlohmann::json::array();
  for (const api::CullingError& e : rec.cullingErrors())
    errors.push_back({{"tile", e.tile}, {"subtile", e.subtile}, {"light", e.light}, {"stage", api::cullStageName(e.stage)},
                      {"x", e.pixel_x}, {"y", e.pixel_y}, {"value", e.value}});
  d["culling_errors"] = errors;
  d["culling_error_total"] = rec.cullingErrorTotal();
  return d;
}

}  // namespace tileshade::cli
