// cli/render_debug_outputs.cpp — parsing and writing render's recording outputs.
#include "cli/render_debug_outputs.h"

#include <cstdio>
#include <filesystem>

#include "cli/debug_exr.h"
#include "cli/debug_views.h"
#include "cli/report_charts.h"
#include "cli/report_data.h"
#include "cli/report_html.h"
#include "cli/trace_json.h"
#include "permutations/permutation_key.h"
#include "scene/atomic_file.h"

namespace tileshade::cli {

uint64_t reportCullingValidation(const api::FrameRecording& rec, std::FILE* out) {
  const std::span<const api::CullingError> errors = rec.cullingErrors();
  for (const api::CullingError& e : errors) {
    const int tx = e.tile % rec.tilesX(), ty = e.tile / rec.tilesX();
    std::fprintf(out,
                 "culling error: tile %d (%d,%d) subtile %d: light %u removed by the %s stage contributes %.9g at pixel (%d, %d)\n",
                 e.tile, tx, ty, e.subtile, e.light, api::cullStageName(e.stage), double(e.value), e.pixel_x, e.pixel_y);
  }
  const uint64_t total = rec.cullingErrorTotal();
  if (total > errors.size())
    std::fprintf(out, "culling errors: %llu more not listed\n", (unsigned long long)(total - errors.size()));
  std::fprintf(out, "validate-culling: %llu subtiles, %llu removed (subtile, light) pairs shaded by brute force, %llu errors\n",
               (unsigned long long)rec.subtilesValidated(), (unsigned long long)rec.lightsValidated(),
               (unsigned long long)total);
  return total;
}

double debugPassSeconds(const api::FrameRecording& rec) {
  uint64_t ns = 0;
  for (const api::TileRecord& t : rec.tiles()) ns += t.phase_ns[api::kPhaseDebug];
  return rec.workers() > 0 ? double(ns) * 1e-9 / rec.workers() : 0.0;
}

nlohmann::json recordingJson(const RecordedFrame& f) {
  const api::FrameRecording& rec = *f.recorder;
  nlohmann::json keys = nlohmann::json::array(), cost = nlohmann::json::array(), lights = nlohmann::json::array(),
                 res = nlohmann::json::array(), run = nlohmann::json::array();
  for (const api::SubtileRecord& s : rec.subtiles()) {
    keys.push_back(s.passes ? keyToId(PermutationKey{s.key}) : "");
    run.push_back(s.passes ? keyToId(PermutationKey{s.run_key}) : "");
    cost.push_back(uint64_t(s.cull_ns) + s.shade_ns);
    lights.push_back(s.lights[api::kStageNormalCone]);
    res.push_back(api::resolutionName(s.resolution));
  }
  return {{"width", rec.width()}, {"height", rec.height()}, {"tiles_x", rec.tilesX()}, {"tiles_y", rec.tilesY()},
          {"subtile_order", "tile-major (row-major tiles), 8 subtiles per tile, 2 per row"},
          {"subtile_key", keys}, {"subtile_run_key", run}, {"subtile_cost_ns", cost}, {"subtile_lights", lights},
          {"subtile_resolution", res}, {"debug_pass_seconds", debugPassSeconds(rec)}};
}

DebugOutputFiles::~DebugOutputFiles() {
  if (created_dir_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(created_dir_, ec);  // only removes it when empty: never a user's file
}

FileWriter outImageWriter(const DebugOutputRequest& req, const RecordedFrame& f) {
  if (req.debug_layers) return debugExrWriter(*f.image, f.scene->gbuffer, *f.recorder);
  return hdrExrWriter(*f.image);
}

bool stageDebugOutputs(const DebugOutputRequest& req, const RecordedFrame& f, OutputTransaction* outputs,
                       DebugOutputFiles* files, std::string* err) {
  if (!req.debug_exr.empty()) {
    if (!outputs->stage(req.debug_exr, debugExrWriter(*f.image, f.scene->gbuffer, *f.recorder), err)) return false;
    files->written_.push_back(req.debug_exr);
  }
  if (!req.trace.empty()) {
    if (!outputs->stage(req.trace, frameTrace(*f.recorder, f.label).dump() + "\n", err)) return false;
    files->written_.push_back(req.trace);
  }
  if (!req.report.empty()) {
    std::string html;
    const nlohmann::json data = reportData(f);
    if (!reportHtml(data, reportCharts(data, f.recorder->pixelLights()), &html, err)) {
      *err = req.report + ": " + *err;
      return false;
    }
    if (!outputs->stage(req.report, html, err)) return false;
    files->written_.push_back(req.report);
  }
  if (!req.debug_png.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(req.debug_png, ec)) {
      if (!fs::create_directory(req.debug_png, ec)) {
        *err = req.debug_png + ": cannot create the directory (" + (ec ? ec.message() : "exists and is not a directory") + ")";
        return false;
      }
      files->created_dir_ = req.debug_png;
    }
    for (const ViewImage& v : renderViews(*f.image, *f.recorder)) {
      const std::string p = (fs::path(req.debug_png) / (v.name + ".png")).string();
      std::vector<uint8_t> png;
      std::string what;
      if (!encodePngRgba(v.image, &png, &what)) {
        *err = p + ": " + what;
        return false;
      }
      if (!outputs->stage(p, std::string(png.begin(), png.end()), err)) return false;
      files->written_.push_back(p);
    }
  }
  return true;
}

}  // namespace tileshade::cli
