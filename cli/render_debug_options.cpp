// cli/render_debug_options.cpp — render's recording options: their help, parsing, and the
// refusals (reference mode, two outputs at one path) made before anything is rendered.
#include <cstdlib>
#include <filesystem>

#include "cli/render_debug_outputs.h"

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
      {"record", "", "record every tile and subtile (as every output above does): --stats then holds them, for tileshade report A B"},
  };
}

std::vector<std::string> DebugOutputRequest::paths() const {
  std::vector<std::string> p;
  for (const std::string* s : {&debug_exr, &trace, &report, &debug_png})
    if (!s->empty()) p.push_back(*s);
  return p;
}

bool DebugOutputRequest::checkDestinations(std::string* err) const {
  for (const std::string* s : {&debug_exr, &trace, &report})
    if (!s->empty() && !checkOutputDestination(*s, err)) return false;
  if (debug_png.empty()) return true;
  std::filesystem::path dir(debug_png);
  if (!dir.has_filename()) dir = dir.parent_path();  // "out/views/" names out/views
  const std::filesystem::path parent = dir.parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    return *err = debug_png + ": cannot create: directory '" + parent.string() + "' does not exist", false;
  return true;
}

bool parseDebugOutputs(const Arguments& args, bool reference_mode, DebugOutputRequest* r, std::string* err) {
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
  return true;
}

}  // namespace tileshade::cli
