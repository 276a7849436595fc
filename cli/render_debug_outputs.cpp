// cli/render_debug_outputs.cpp — parsing and writing render's recording outputs.
#include "cli/render_debug_outputs.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "cli/debug_exr.h"
#include "cli/debug_views.h"
#include "cli/report_data.h"
#include "cli/report_html.h"
#include "cli/trace_json.h"
#include "scene/atomic_file.h"

namespace tileshade::cli {

std::vector<OptionSpec> debugOutputOptions() {
  return {
      {"debug-exr", "F.exr", "write a multi-layer EXR: beauty + debug.* + gbuffer.* layers (docs/visualisation.md)"},
      {"debug-layers", "", "write those layers into --out as well"},
      {"trace", "F.json", "write a Chrome trace-event file: one track per worker, one slice per tile"},
      {"report", "F.html", "write a self-contained HTML report with switchable overlays"},
      {"debug-png", "DIR", "write one PNG per debug view into DIR"},
      {"validate-culling", "", "shade every culled light by brute force; report any with a non-zero contribution"},
      {"validate-rate", "R", "validate this fraction of subtiles (default 1)"},
      {"record", "", "record every tile and subtile; with --stats, add them to the JSON"},
  };
}

bool parseDebugOutputs(const Arguments& args, bool reference_mode, const std::vector<std::string>& paths,
                       DebugOutputRequest* r, std::string* err) {
  r->debug_exr = args.get("debug-exr");
  r->trace = args.get("trace");
  r->report = args.get("report");
  r->debug_png = args.get("debug-png");
  r->debug_layers = args.has("debug-layers");
  r->validate = args.has("validate-culling") || args.has("validate-rate");
  r->record = args.has("record");
  if (args.has("validate-rate")) {
    const std::string v = args.get("validate-rate");
    char* end = nullptr;
    const double f = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(f > 0.0 && f <= 1.0)) {
      *err = "option --validate-rate: expected a fraction in (0, 1], got '" + v + "'";
      return false;
    }
    r->validate_rate = f;
  }
  if (reference_mode && r->wantsRecorder()) {
    for (const char* o : {"report", "debug-exr", "trace", "debug-png", "debug-layers", "validate-culling", "validate-rate", "record"})
      if (args.has(o)) {
        *err = std::string("--") + o + " needs the tile pipeline, and --mode reference has no tiles (use --mode perm or uber)";
        return false;
      }
  }
  // Two outputs at one path would overwrite each other: refuse before rendering.
  std::vector<std::pair<std::string, std::string>> outs;
  for (const std::string& p : paths)
    if (!p.empty()) outs.push_back({p, p});
  for (const auto& [name, value] : {std::pair<std::string, std::string>{"--debug-exr", r->debug_exr},
                                    {"--trace", r->trace}, {"--report", r->report}, {"--debug-png", r->debug_png}})
    if (!value.empty()) outs.push_back({name + " " + value, value});
  std::set<std::string> seen;
  for (size_t i = 0; i < outs.size(); ++i) {
    std::error_code ec;
    const std::string canon = std::filesystem::weakly_canonical(outs[i].second, ec).string();
    const std::string key = ec ? outs[i].second : canon;
    for (size_t j = 0; j < i; ++j) {
      const std::string other = std::filesystem::weakly_canonical(outs[j].second, ec).string();
      if ((ec ? outs[j].second : other) == key) {
        *err = outs[i].second + ": two outputs at the same path (" + outs[j].first + " and " + outs[i].first + ")";
        return false;
      }
    }
    seen.insert(key);
  }
  return true;
}

uint64_t reportCullingValidation(const FrameRecorder& rec, std::FILE* out) {
  const std::vector<CullingError> errors = rec.cullingErrors();
  for (const CullingError& e : errors) {
    const int tx = e.tile % rec.tilesX(), ty = e.tile / rec.tilesX();
    std::fprintf(out,
                 "culling error: tile %d (%d,%d) subtile %d: light %u removed by the %s stage contributes %.9g at pixel (%d, %d)\n",
                 e.tile, tx, ty, e.subtile, e.light, cullStageName(e.stage), double(e.value), e.pixel_x, e.pixel_y);
  }
  const uint64_t total = rec.cullingErrorTotal();
  if (total > errors.size())
    std::fprintf(out, "culling errors: %llu more not listed\n", (unsigned long long)(total - errors.size()));
  std::fprintf(out, "validate-culling: %llu subtiles, %llu removed (subtile, light) pairs shaded by brute force, %llu errors\n",
               (unsigned long long)rec.subtilesValidated(), (unsigned long long)rec.lightsValidated(),
               (unsigned long long)total);
  return total;
}

nlohmann::json recordingJson(const RecordedFrame& f) {
  const FrameRecorder& rec = *f.recorder;
  nlohmann::json keys = nlohmann::json::array(), cost = nlohmann::json::array(), lights = nlohmann::json::array(),
                 res = nlohmann::json::array(), run = nlohmann::json::array();
  for (const SubtileRecord& s : rec.subtiles()) {
    keys.push_back(s.passes ? keyToId(PermutationKey{s.key}) : "");
    run.push_back(s.passes ? keyToId(PermutationKey{s.run_key}) : "");
    cost.push_back(uint64_t(s.cull_ns) + s.shade_ns);
    lights.push_back(s.lights[kStageNormalCone]);
    res.push_back(resolutionName(s.resolution));
  }
  return {{"width", rec.width()}, {"height", rec.height()}, {"tiles_x", rec.tilesX()}, {"tiles_y", rec.tilesY()},
          {"subtile_order", "tile-major (row-major tiles), 8 subtiles per tile, 2 per row"},
          {"subtile_key", keys}, {"subtile_run_key", run}, {"subtile_cost_ns", cost}, {"subtile_lights", lights},
          {"subtile_resolution", res}};
}

bool writeOutImage(const DebugOutputRequest& req, const std::string& path, const RecordedFrame& f, std::string* err) {
  if (req.debug_layers) return writeDebugExr(path, *f.image, f.scene->gbuffer, *f.recorder, err);
  return writeHdrExr(path, *f.image, err);
}

bool writeDebugOutputs(const DebugOutputRequest& req, const RecordedFrame& f, std::vector<std::string>* written,
                       std::string* err) {
  if (!req.debug_exr.empty()) {
    if (!writeDebugExr(req.debug_exr, *f.image, f.scene->gbuffer, *f.recorder, err)) return false;
    written->push_back(req.debug_exr);
  }
  if (!req.trace.empty()) {
    if (!writeBytesAtomically(req.trace, frameTrace(*f.recorder, f.label).dump() + "\n", err)) return false;
    written->push_back(req.trace);
  }
  if (!req.report.empty()) {
    std::string html;
    if (!reportHtml(reportData(f), &html, err)) {
      *err = req.report + ": " + *err;
      return false;
    }
    if (!writeBytesAtomically(req.report, html, err)) return false;
    written->push_back(req.report);
  }
  if (!req.debug_png.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(req.debug_png, ec)) {
      if (!fs::create_directory(req.debug_png, ec)) {
        *err = req.debug_png + ": cannot create the directory (" + (ec ? ec.message() : "exists and is not a directory") + ")";
        return false;
      }
      written->push_back(req.debug_png);  // removed (when empty) if a later output fails
    }
    for (const ViewImage& v : renderViews(*f.image, *f.recorder)) {
      const std::string p = (fs::path(req.debug_png) / (v.name + ".png")).string();
      if (!writePngRgba(p, v.image, err)) return false;
      written->insert(written->end() - (written->back() == req.debug_png ? 1 : 0), p);
    }
  }
  return true;
}

}  // namespace tileshade::cli
