// overlay_runtime/frame_recording.cpp — the per-frame recorder's storage (see frame_recording.h).
#include "overlay_runtime/frame_recording.h"

#include <algorithm>

namespace tileshade {

const char* cullStageName(int stage) {
  static const char* const kNames[kCullStages] = {"camera", "tile", "bounds", "clip-planes", "stencil", "normal-cone"};
  return stage >= 0 && stage < kCullStages ? kNames[stage] : "?";
}

const char* resolutionName(RecordedResolution r) {
  switch (r) {
    case RecordedResolution::NotShaded: return "not shaded";
    case RecordedResolution::Exact: return "exact";
    case RecordedResolution::Superset: return "superset";
    case RecordedResolution::ResidentSubstitute: return "resident substitute";
    case RecordedResolution::Uber: return "übershader";
  }
  return "?";
}

const char* tilePhaseName(int phase) {
  static const char* const kNames[kTilePhases] = {"dma in",   "scan",    "cull tile", "light dma", "cull subtiles + classify",
                                                  "shade",    "dma out", "debug passes"};
  return phase >= 0 && phase < kTilePhases ? kNames[phase] : "?";
}

void FrameRecorder::beginFrame(int width, int height, int tiles_x, int tiles_y, int workers) {
  width_ = width;
  height_ = height;
  tiles_x_ = tiles_x;
  tiles_y_ = tiles_y;
  workers_ = workers;
  const size_t tiles = size_t(tiles_x) * size_t(tiles_y);
  tiles_.assign(tiles, TileRecord{});
  subtiles_.assign(tiles * 8, SubtileRecord{});
  if (options_.pixel_lights) pixel_lights_.assign(size_t(width) * size_t(height), 0);
  else pixel_lights_.clear();
  if (options_.validate_culling) errors_.assign(kErrorRoom, CullingError{});
  else errors_.clear();
  error_total_.store(0);
  validated_.store(0);
  lights_validated_.store(0);
  origin_ = std::chrono::steady_clock::now();
}

void FrameRecorder::locate(int x, int y, int tiles_x, int* tile, int* slot) {
  const int tx = x / int(TS_TILE_SIZE), ty = y / int(TS_TILE_SIZE);
  *tile = ty * tiles_x + tx;
  *slot = ((y % int(TS_TILE_SIZE)) / int(TS_SUBTILE_H)) * 2 + (x % int(TS_TILE_SIZE)) / int(TS_SUBTILE_W);
}

bool FrameRecorder::sampledForValidation(int tile, int slot) const {
  if (options_.validate_rate >= 1.0) return true;
  if (options_.validate_rate <= 0.0) return false;
  // A fixed hash of the subtile id: the same sample every frame, spread over the screen.
  uint32_t h = uint32_t(tile) * 8u + uint32_t(slot);
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return double(h) / 4294967296.0 < options_.validate_rate;
}

void FrameRecorder::addCullingError(const CullingError& e) {
  // Slots are claimed by the counter in a vector sized in beginFrame: no allocation, no lock.
  const uint64_t n = error_total_.fetch_add(1);
  if (n < errors_.size()) errors_[size_t(n)] = e;
}

std::vector<CullingError> FrameRecorder::cullingErrors() const {
  const size_t n = size_t(std::min<uint64_t>(error_total_.load(), errors_.size()));
  std::vector<CullingError> out(errors_.begin(), errors_.begin() + std::ptrdiff_t(n));
  std::sort(out.begin(), out.end(), [](const CullingError& a, const CullingError& b) {
    return a.tile != b.tile ? a.tile < b.tile : a.subtile != b.subtile ? a.subtile < b.subtile : a.light < b.light;
  });
  return out;
}

}  // namespace tileshade
