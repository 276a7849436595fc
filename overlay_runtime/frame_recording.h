// overlay_runtime/frame_recording.h — what the runtime decided and what it cost, per tile and
// per subtile, recorded during the real frame (RenderOptions::recorder; null = off).
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <vector>

#include "master_shader/kernel_abi.h"
#include "overlay_runtime/kernel_resolver.h"

namespace tileshade {

/// How a subtile's kernel was chosen (docs/visualisation.md, layer debug.resolution).
enum class RecordedResolution : uint8_t {
  NotShaded = 0,           ///< all sky, outside the frame, or an all-sky tile
  Exact = 1,               ///< the catalog's permutation for the canonical key
  Superset = 2,            ///< the cheapest built superset (loaded or resident)
  ResidentSubstitute = 3,  ///< a resident superset within --resident-slack, instead of a load
  Uber = 4,                ///< the übershader
};

/// The culling stages, in the order they run. lights[stage] is what survives that stage.
enum CullStage : uint8_t {
  kStageCamera = 0,      ///< frame setup: the camera frustum (lights of the file -> visible)
  kStageTile = 1,        ///< the 64x64 tile cull (visible -> tile list)
  kStageBounds = 2,      ///< the subtile's rectangle and depth bounds
  kStageClipPlanes = 3,  ///< a clip plane excludes the whole subtile
  kStageStencil = 4,     ///< no pixel's stencil matches the light's mask
  kStageNormalCone = 5,  ///< the light is behind every normal of the subtile
  kCullStages = 6,
};
const char* cullStageName(int stage);
const char* resolutionName(RecordedResolution r);

/// One subtile's record: the fields of tileshade/subtile_record.def (each one's meaning is there).
struct SubtileRecord {
#define TS_SUBTILE_FIELD(Type, Name, Init, Doc) Type Name = Init;
#define TS_SUBTILE_ARRAY(Type, Name, Count, Doc) Type Name[Count] = {};
#include "tileshade/subtile_record.def"
};

/// A tile's phases: render_stats.def's timers in its order (each tile's value is its share of that
/// timer), then kPhaseDebug: the recorder's own per-pixel light count and culling validation (0
/// without them), inside the tile's start..end but in no other phase nor any subtile's cost.
enum TilePhase : uint8_t {
  kPhaseDmaIn, kPhaseScan, kPhaseCullTile, kPhaseLightDma, kPhaseCullSubtile, kPhaseShade, kPhaseDmaOut, kPhaseDebug,
  kTilePhases
};
const char* tilePhaseName(int phase);

struct TileRecord {
  int32_t worker = -1;
  uint64_t start_ns = 0, end_ns = 0;  ///< since the frame's start (steady clock, shared by workers)
  uint32_t passes = 0, lights = 0;    ///< light passes; lights kept by the tile cull
  uint8_t all_sky = 0;
  /// Each phase as one interval since the frame start (phases of a tile run back to back, except
  /// that the light copy, subtile culling and shading interleave: their begin/end span the
  /// interleaved block).
  uint64_t phase_begin_ns[kTilePhases] = {}, phase_ns[kTilePhases] = {};
};

/// One removed light whose contribution on the subtile was not exactly zero.
struct CullingError {
  int tile = 0, subtile = 0;  ///< tile index (row-major), subtile 0..7 within it
  uint32_t light = 0;         ///< index in the lights file
  uint8_t stage = 0;          ///< CullStage that removed it
  int pixel_x = 0, pixel_y = 0;  ///< first pixel with a non-zero contribution
  float value = 0;               ///< its largest channel there
};

class FrameRecorder {
 public:
  struct Options {
    bool pixel_lights = false;      ///< per-pixel count of lights with a non-zero contribution
    bool validate_culling = false;  ///< shade every removed light by brute force (see docs)
    double validate_rate = 1.0;     ///< fraction of subtiles validated (deterministic sample)
  };
  FrameRecorder() = default;
  explicit FrameRecorder(const Options& o) : options_(o) {}
  const Options& options() const { return options_; }

  /// Sizes every record for the frame (the only allocation) and starts its clock.
  void beginFrame(int width, int height, int tiles_x, int tiles_y, int workers);
  int width() const { return width_; }
  int height() const { return height_; }
  int tilesX() const { return tiles_x_; }
  int tilesY() const { return tiles_y_; }
  int workers() const { return workers_; }
  std::chrono::steady_clock::time_point origin() const { return origin_; }
  uint64_t nsSinceOrigin(std::chrono::steady_clock::time_point t) const {
    return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(t - origin_).count());
  }

  TileRecord& tile(int t) { return tiles_[size_t(t)]; }
  const TileRecord& tile(int t) const { return tiles_[size_t(t)]; }
  SubtileRecord& subtile(int t, int s) { return subtiles_[size_t(t) * 8 + size_t(s)]; }
  const SubtileRecord& subtile(int t, int s) const { return subtiles_[size_t(t) * 8 + size_t(s)]; }
  /// The subtile covering frame pixel (x, y), and its tile / slot.
  static void locate(int x, int y, int tiles_x, int* tile, int* slot);
  const std::vector<SubtileRecord>& subtiles() const { return subtiles_; }
  const std::vector<TileRecord>& tiles() const { return tiles_; }
  /// Row-major width x height counts (empty unless options().pixel_lights).
  std::vector<uint16_t>& pixelLights() { return pixel_lights_; }
  const std::vector<uint16_t>& pixelLights() const { return pixel_lights_; }

  /// Whether subtile (tile, slot) is in the --validate-rate sample.
  bool sampledForValidation(int tile, int slot) const;
  /// Adds an error (thread-safe, no allocation: beyond the reserved room only counted).
  void addCullingError(const CullingError& e);
  /// Errors found (recorded ones first); total() counts those beyond the room too.
  std::vector<CullingError> cullingErrors() const;
  uint64_t cullingErrorTotal() const { return error_total_.load(); }
  uint64_t subtilesValidated() const { return validated_.load(); }
  uint64_t lightsValidated() const { return lights_validated_.load(); }
  void countValidated(uint64_t lights, bool first_pass) {
    if (first_pass) validated_.fetch_add(1, std::memory_order_relaxed);
    lights_validated_.fetch_add(lights, std::memory_order_relaxed);
  }

 private:
  static constexpr size_t kErrorRoom = 4096;
  Options options_;
  int width_ = 0, height_ = 0, tiles_x_ = 0, tiles_y_ = 0, workers_ = 0;
  std::chrono::steady_clock::time_point origin_{};
  std::vector<TileRecord> tiles_;
  std::vector<SubtileRecord> subtiles_;
  std::vector<uint16_t> pixel_lights_;
  std::vector<CullingError> errors_;
  std::atomic<uint64_t> error_total_{0}, validated_{0}, lights_validated_{0};
};

}  // namespace tileshade
