// cli/trace_json.cpp — trace events ("X" complete events, microseconds) from the tile records.
#include "cli/trace_json.h"

#include <algorithm>

namespace tileshade::cli {

nlohmann::json frameTrace(const api::FrameRecording& rec, const std::string& label) {
  nlohmann::json events = nlohmann::json::array();
  events.push_back({{"name", "process_name"}, {"ph", "M"}, {"pid", 1}, {"tid", 0}, {"args", {{"name", "tileshade " + label}}}});
  for (int w = 0; w < rec.workers(); ++w) {
    events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", w}, {"args", {{"name", "worker " + std::to_string(w)}}}});
    events.push_back({{"name", "thread_sort_index"}, {"ph", "M"}, {"pid", 1}, {"tid", w}, {"args", {{"sort_index", w}}}});
  }
  auto us = [](uint64_t ns) { return double(ns) / 1000.0; };
  for (int t = 0; t < int(rec.tiles().size()); ++t) {
    const api::TileRecord& r = rec.tile(t);
    if (r.worker < 0) continue;
    const int tx = t % rec.tilesX(), ty = t / rec.tilesX();
    auto slice = [&](const std::string& name, uint64_t begin, uint64_t dur, nlohmann::json args) {
      begin = std::clamp(begin, r.start_ns, r.end_ns);
      dur = std::min(dur, r.end_ns - begin);
      events.push_back({{"name", name}, {"cat", "tile"}, {"ph", "X"}, {"pid", 1}, {"tid", r.worker},
                        {"ts", us(begin)}, {"dur", us(dur)}, {"args", std::move(args)}});
    };
    nlohmann::json phases;
    for (int p = 0; p < api::kTilePhases; ++p) phases[api::tilePhaseName(p)] = r.phase_ns[p];
    slice("tile " + std::to_string(t) + " (" + std::to_string(tx) + "," + std::to_string(ty) + ")", r.start_ns,
          r.end_ns - r.start_ns,
          {{"tile", t}, {"x", tx}, {"y", ty}, {"lights", r.lights}, {"passes", r.passes}, {"all_sky", bool(r.all_sky)},
           {"phase_ns", phases}});
    for (int p : {api::kPhaseDmaIn, api::kPhaseScan, api::kPhaseCullTile})
      if (p != api::kPhaseCullTile || !r.all_sky) slice(api::tilePhaseName(p), r.phase_begin_ns[p], r.phase_ns[p], nlohmann::json::object());
    if (!r.all_sky) {
      // The light copy, subtile culling, shading and the debug passes interleave subtile by
      // subtile: one slice spans them, with their sums laid back to back inside it.
      const uint64_t b = r.phase_begin_ns[api::kPhaseCullSubtile];
      const uint64_t e = std::max(b, r.phase_begin_ns[api::kPhaseDmaOut]);
      slice("subtile passes", b, e - b, {{"note", "children: per-phase sums, laid back to back"}});
      uint64_t at = b;
      for (int p : {api::kPhaseLightDma, api::kPhaseCullSubtile, api::kPhaseShade, api::kPhaseDebug}) {
        if (!r.phase_ns[p]) continue;
        const uint64_t d = std::min(r.phase_ns[p], e - at);
        slice(api::tilePhaseName(p), at, d, nlohmann::json::object());
        at += d;
      }
    }
    slice(api::tilePhaseName(api::kPhaseDmaOut), r.phase_begin_ns[api::kPhaseDmaOut], r.phase_ns[api::kPhaseDmaOut], nlohmann::json::object());
  }
  return {{"traceEvents", events}, {"displayTimeUnit", "ns"},
          {"otherData", {{"frame", label}, {"tiles", rec.tiles().size()}, {"workers", rec.workers()}}}};
}

}  // namespace tileshade::cli
