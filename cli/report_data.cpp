// cli/report_data.cpp — gathers what the report shows from the recording and the statistics.
#include "cli/report_data.h"

#include <iterator>
#include <map>
#include <type_traits>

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
               {"validated", rec.options().validate_culling}, {"debug_pass_ms", debugPassSeconds(rec) * 1e3}};
  // The optimisations this frame ran without (render --disable), so a report of a measurement says so.
  if (f.stats_json && f.stats_json->contains("disabled_optimisations"))
    d["meta"]["disabled_optimisations"] = (*f.stats_json)["disabled_optimisations"];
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

/// One column per subtile field of tileshade/subtile_record.def (tile-major, 8 per tile; `lights`
/// one column per culling stage), and the keys the subtiles ran: `key` is then an index into the
/// palette (-1: not shaded) and `run` one into run_keys, instead of key bits.
void addSubtileColumns(const api::FrameRecording& rec, const KeyPalette& palette, nlohmann::json& d) {
  std::map<uint32_t, int> run_index;
  nlohmann::json run_keys = nlohmann::json::array();
  nlohmann::json cols = nlohmann::json::object(), col_run = nlohmann::json::array();
#define TS_SUBTILE_FIELD(Type, Name, Init, Doc) cols[#Name] = nlohmann::json::array();
#define TS_SUBTILE_ARRAY(Type, Name, Count, Doc) \
  for (size_t k = 0; k < std::extent_v<decltype(api::SubtileRecord::Name)>; ++k) cols[#Name].push_back(nlohmann::json::array());
#include "tileshade/subtile_record.def"
  for (const api::SubtileRecord& s : rec.subtiles()) {
#define TS_SUBTILE_FIELD(Type, Name, Init, Doc) cols[#Name].push_back(int64_t(s.Name));  // enums as their numbers
#define TS_SUBTILE_ARRAY(Type, Name, Count, Doc) \
  for (size_t k = 0; k < std::size(s.Name); ++k) cols[#Name][k].push_back(s.Name[k]);
#include "tileshade/subtile_record.def"
    cols["key"].back() = s.passes ? palette.indexOf(s.key) : -1;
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
  }
  cols.erase("run_key");  // as `run`, an index into run_keys
  cols["run"] = col_run;
  d["run_keys"] = run_keys;
  d["subtiles"] = cols;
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
                     {"cost", r.costNs()}, {"passes", r.passes}, {"all_sky", bool(r.all_sky)}, {"phases", phases}});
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
