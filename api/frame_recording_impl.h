// api/frame_recording_impl.h — what a public FrameRecording holds, and its copy from the runtime's
// FrameRecorder after a frame (only while recording: the frame itself never touches it).
#pragma once
#include <memory>
#include <vector>

#include "overlay_runtime/catalog.h"
#include "overlay_runtime/frame_recording.h"
#include "tileshade/frame_recording.h"

namespace tileshade::api {

struct FrameRecording::Impl {
  bool recorded = false;
  RecordingOptions options;
  int width = 0, height = 0, tiles_x = 0, tiles_y = 0, workers = 0;
  std::vector<TileRecord> tiles;
  std::vector<SubtileRecord> subtiles;
  std::vector<uint16_t> pixel_lights;
  std::vector<CullingError> errors;  ///< sorted like FrameRecorder::cullingErrors()
  uint64_t error_total = 0, subtiles_validated = 0, lights_validated = 0;
  std::shared_ptr<const tileshade::Catalog> catalog;  ///< null in Ubershader mode
  KernelIsa isa = KernelIsa::Avx2;                    ///< the frame's
};

/// Copies the frame `rec` recorded, with the catalog it ran from (null: Ubershader mode) and its
/// ISA, into *out (reusing its capacity).
void copyRecording(const FrameRecorder& rec, std::shared_ptr<const tileshade::Catalog> catalog, KernelIsa isa,
                   FrameRecording::Impl* out);

}  // namespace tileshade::api
