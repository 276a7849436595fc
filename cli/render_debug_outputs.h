// cli/render_debug_outputs.h — render's recording outputs: --debug-exr, --debug-layers, --trace,
// --report, --debug-png, --validate-culling, --record (docs/visualisation.md).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "tileshade/frame_recording.h"
#include "tileshade/renderer.h"
#include "scene/atomic_file.h"
#include "scene/default_scene.h"
#include "scene/hdr_image.h"

namespace tileshade::cli {

struct DebugOutputRequest {
  std::string debug_exr, trace, report, debug_png;
  bool debug_layers = false;  ///< the debug layers go into --out as well
  bool validate = false;
  bool record = false;        ///< per-subtile records in --stats
  double validate_rate = 1.0;
  bool wantsRecorder() const {
    return !debug_exr.empty() || !trace.empty() || !report.empty() || !debug_png.empty() || debug_layers || validate || record;
  }
  bool wantsPixelLights() const { return !debug_exr.empty() || !report.empty() || !debug_png.empty() || debug_layers; }
  /// What the renderer records besides the tile and subtile records (with wantsRecorder()).
  api::RecordingOptions recordingOptions() const { return {wantsPixelLights(), validate, validate_rate}; }
  /// The files it names (--debug-png: the directory), for checkDistinctOutputs.
  std::vector<std::string> paths() const;
  /// False with *err when one of them cannot be written (a missing directory; --debug-png: a
  /// missing parent of the directory it creates), checked before the frame.
  bool checkDestinations(std::string* err) const;
};

/// In cli/render_debug_options.cpp (part of the executable, with the argument parser).
std::vector<OptionSpec> debugOutputOptions();
/// Parses the options and refuses what cannot work: any of them with --mode reference (no tiles).
bool parseDebugOutputs(const Arguments& args, bool reference_mode, DebugOutputRequest* out, std::string* err);

/// Everything the outputs describe: the scene, the frame, and what the public renderer said of it.
struct RecordedFrame {
  const Scene* scene = nullptr;
  const HdrImage* image = nullptr;
  const api::FrameRecording* recorder = nullptr;  ///< api::Renderer::recording()
  const api::RenderStatistics* stats = nullptr;
  const nlohmann::json* stats_json = nullptr;     ///< api::Renderer::statisticsJson(), parsed
  std::string label, mode_name;
};

/// Prints --validate-culling's result (errors with tile, subtile, light and stage) to `out`;
/// returns the error count.
uint64_t reportCullingValidation(const api::FrameRecording& rec, std::FILE* out);

/// The per-subtile records as the "recording" section of --stats (with debug_pass_seconds).
nlohmann::json recordingJson(const RecordedFrame& frame);

/// The part of the frame the recorder's own per-pixel passes took (the exact per-pixel light count
/// and culling validation, TilePhase kPhaseDebug): summed over tiles, over the workers; 0 without
/// them. The frame time includes it, so outputs that print the frame time say it beside.
double debugPassSeconds(const api::FrameRecording& rec);

/// What stageDebugOutputs() did: the files it staged (for the "wrote" lines) and a --debug-png
/// directory it created, removed again on destruction unless keep() (the render then failed).
class DebugOutputFiles {
 public:
  DebugOutputFiles() = default;
  DebugOutputFiles(const DebugOutputFiles&) = delete;
  DebugOutputFiles& operator=(const DebugOutputFiles&) = delete;
  ~DebugOutputFiles();
  void keep() { created_dir_.clear(); }
  const std::vector<std::string>& written() const { return written_; }

 private:
  friend bool stageDebugOutputs(const struct DebugOutputRequest&, const struct RecordedFrame&, OutputTransaction*,
                                DebugOutputFiles*, std::string*);
  std::vector<std::string> written_;
  std::string created_dir_;
};

/// Stages the requested outputs except --out itself into `outputs` (renamed into place only when
/// every output of the render was written). --debug-layers is handled by outImageWriter().
bool stageDebugOutputs(const DebugOutputRequest& req, const RecordedFrame& frame, OutputTransaction* outputs,
                       DebugOutputFiles* files, std::string* err);
/// The writer of --out: with --debug-layers the multi-layer EXR, else the beauty EXR.
FileWriter outImageWriter(const DebugOutputRequest& req, const RecordedFrame& frame);

}  // namespace tileshade::cli
