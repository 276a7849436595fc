// include/tileshade/frame_recording.h — what the renderer decided and what it cost, per 64x64
// tile and per 32x16 subtile, recorded during a real frame (RendererOptions::record;
// docs/embedding.md, docs/visualisation.md describes every field as a debug layer).
//
// Ownership: a FrameRecording is a value the Renderer fills after each successful render() while
// recording is on; Renderer::recording() returns the last one (valid until the next render() or
// the Renderer's destruction). It keeps no pointer into a view, a light list or the catalog.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

namespace tileshade::api {

/// How a subtile's kernel was chosen (layer debug.resolution).
enum class RecordedResolution : uint8_t {
  NotShaded = 0,           ///< all sky, outside the frame, or an all-sky tile
  Exact = 1,               ///< the catalog's permutation for the canonical key
  Superset = 2,            ///< the cheapest built superset (loaded or resident)
  ResidentSubstitute = 3,  ///< a resident superset within resident_slack, instead of a load
  Uber = 4,                ///< the übershader
};
/// What the overlay cache did for a subtile (the worst over its light passes).
enum class CacheEvent : uint8_t { None = 0, Hit = 1, Miss = 2, TooLarge = 3 };

/// The culling stages, in the order they run. SubtileRecord::lights[stage] is what survives it.
enum CullStage : uint8_t {
  kStageCamera = 0,      ///< frame setup: the camera frustum (lights of the list -> visible)
  kStageTile = 1,        ///< the 64x64 tile cull (visible -> tile list)
  kStageBounds = 2,      ///< the subtile's rectangle and depth bounds
  kStageClipPlanes = 3,  ///< a clip plane excludes the whole subtile
  kStageStencil = 4,     ///< no pixel's stencil matches the light's mask
  kStageNormalCone = 5,  ///< the light is behind every normal of the subtile
  kCullStages = 6,
};
/// The phases of one tile: the frame statistics' phase timers, each tile's share (light dma: the
/// copy of the tile's lights into the local store), then kPhaseDebug, the recorder's own per-pixel
/// light count and culling validation (0 without them), inside the tile's start..end but in no
/// other phase or subtile cost. Index by name: kPhaseLightDma was inserted after kPhaseCullTile
/// (the values after it moved up by one), and a new phase would enter in the timers' order.
enum TilePhase : uint8_t {
  kPhaseDmaIn, kPhaseScan, kPhaseCullTile, kPhaseLightDma, kPhaseCullSubtile, kPhaseShade, kPhaseDmaOut, kPhaseDebug,
  kTilePhases
};
const char* cullStageName(int stage);          ///< "camera", "tile", ... ("?" out of range)
const char* resolutionName(RecordedResolution r);  ///< "exact", "superset", ...
const char* tilePhaseName(int phase);          ///< "dma in", "scan", ...

/// One subtile's record: the fields of tileshade/subtile_record.def, whose `Doc` column says what
/// each means (docs/visualisation.md's table of the fields too).
struct SubtileRecord {
#define TS_SUBTILE_FIELD(Type, Name, Init, Doc) Type Name = Init;
#define TS_SUBTILE_ARRAY(Type, Name, Count, Doc) Type Name[Count] = {};
#include "tileshade/subtile_record.def"
};

struct TileRecord {
  int32_t worker = -1;                ///< the worker that shaded it (-1: none)
  uint64_t start_ns = 0, end_ns = 0;  ///< since the frame's start (one steady clock for all workers)
  uint32_t passes = 0, lights = 0;    ///< light passes; lights kept by the tile cull
  uint8_t all_sky = 0;
  /// Each phase as one interval since the frame start (the light copy, subtile culling and shading
  /// interleave: their begin/end span the interleaved block).
  uint64_t phase_begin_ns[kTilePhases] = {}, phase_ns[kTilePhases] = {};
  /// What the tile cost the frame: its span less the recorder's own per-pixel passes
  /// (kPhaseDebug), which a frame without a recording does not run. Every cost-per-tile view.
  uint64_t costNs() const {
    const uint64_t span = end_ns > start_ns ? end_ns - start_ns : 0;
    return span - std::min(span, phase_ns[kPhaseDebug]);
  }
};

/// One removed light whose contribution on the subtile was not exactly zero (validate_culling).
struct CullingError {
  int tile = 0, subtile = 0;     ///< tile index (row-major), subtile 0..7 within it
  uint32_t light = 0;            ///< index in the light list
  uint8_t stage = 0;             ///< the CullStage that removed it
  int pixel_x = 0, pixel_y = 0;  ///< first pixel with a non-zero contribution
  float value = 0;               ///< its largest channel there
};

/// What RendererOptions::record records besides the tile and subtile records (both cost time).
struct RecordingOptions {
  bool pixel_lights = false;      ///< per-pixel count of lights with a non-zero contribution
  bool validate_culling = false;  ///< shade every removed light by brute force, record any that contributes
  double validate_rate = 1.0;     ///< fraction (0, 1] of subtiles validated (the same sample every frame)
};

class FrameRecording {
 public:
  FrameRecording();
  ~FrameRecording();
  FrameRecording(FrameRecording&&) noexcept;
  FrameRecording& operator=(FrameRecording&&) noexcept;

  /// True before the first recorded frame.
  bool empty() const;
  const RecordingOptions& options() const;
  int width() const;
  int height() const;
  int tilesX() const;  ///< tiles per row (width / 64, rounded up)
  int tilesY() const;
  int workers() const;
  /// Row-major tiles; subtiles tile-major, 8 per tile (2 per row, 4 rows).
  std::span<const TileRecord> tiles() const;
  const TileRecord& tile(int t) const;
  std::span<const SubtileRecord> subtiles() const;
  const SubtileRecord& subtile(int t, int s) const;
  /// The tile and slot (0..7) of the subtile covering frame pixel (x, y).
  static void locate(int x, int y, int tiles_x, int* tile, int* slot);
  /// Row-major width x height counts (empty unless options().pixel_lights).
  std::span<const uint16_t> pixelLights() const;
  /// The culling errors found, by tile, subtile and light (at most 4096 listed); the totals below
  /// count those beyond the list too.
  std::span<const CullingError> cullingErrors() const;
  uint64_t cullingErrorTotal() const;
  uint64_t subtilesValidated() const;  ///< subtiles whose removed lights were shaded by brute force
  uint64_t lightsValidated() const;    ///< (subtile, light) pairs shaded that way
  /// The code bytes of the frame's catalog's blob for `key_bits` at the frame's ISA; -1 when the
  /// catalog has none or the frame ran in Ubershader mode.
  int64_t kernelBytes(uint32_t key_bits) const;

  struct Impl;  ///< defined inside the library

 private:
  friend class Renderer;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tileshade::api
