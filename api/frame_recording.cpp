// api/frame_recording.cpp — the public FrameRecording: its accessors and the field-by-field copy
// of the runtime's records (separate types; the subtile's fields come from tileshade/subtile_record.def).
#include "tileshade/frame_recording.h"

#include "api/frame_recording_impl.h"

namespace tileshade::api {

namespace {

static_assert(int(kCullStages) == int(tileshade::kCullStages) && int(kTilePhases) == int(tileshade::kTilePhases));
static_assert(int(kPhaseDmaIn) == int(tileshade::kPhaseDmaIn) && int(kPhaseScan) == int(tileshade::kPhaseScan) &&
              int(kPhaseCullTile) == int(tileshade::kPhaseCullTile) &&
              int(kPhaseLightDma) == int(tileshade::kPhaseLightDma) &&
              int(kPhaseCullSubtile) == int(tileshade::kPhaseCullSubtile) &&
              int(kPhaseShade) == int(tileshade::kPhaseShade) && int(kPhaseDmaOut) == int(tileshade::kPhaseDmaOut) &&
              int(kPhaseDebug) == int(tileshade::kPhaseDebug));
static_assert(int(RecordedResolution::Uber) == int(tileshade::RecordedResolution::Uber) &&
              int(CacheEvent::TooLarge) == int(tileshade::CacheEvent::TooLarge));

SubtileRecord publicSubtile(const tileshade::SubtileRecord& s) {
  SubtileRecord r;
#define TS_SUBTILE_FIELD(Type, Name, Init, Doc) r.Name = decltype(r.Name)(s.Name);
#define TS_SUBTILE_ARRAY(Type, Name, Count, Doc) \
  for (size_t k = 0; k < (Count); ++k) r.Name[k] = s.Name[k];
#include "tileshade/subtile_record.def"
  return r;
}

TileRecord publicTile(const tileshade::TileRecord& t) {
  TileRecord r;
  r.worker = t.worker;
  r.start_ns = t.start_ns;
  r.end_ns = t.end_ns;
  r.passes = t.passes;
  r.lights = t.lights;
  r.all_sky = t.all_sky;
  for (int p = 0; p < kTilePhases; ++p) {
    r.phase_begin_ns[p] = t.phase_begin_ns[p];
    r.phase_ns[p] = t.phase_ns[p];
  }
  return r;
}

CullingError publicError(const tileshade::CullingError& e) {
  return CullingError{e.tile, e.subtile, e.light, e.stage, e.pixel_x, e.pixel_y, e.value};
}

/// A recording's data; an empty one's before the first frame (or after a move).
const FrameRecording::Impl& data(const std::unique_ptr<FrameRecording::Impl>& impl) {
  static const FrameRecording::Impl kEmpty;
  return impl ? *impl : kEmpty;
}

}  // namespace

void copyRecording(const FrameRecorder& rec, std::shared_ptr<const tileshade::Catalog> catalog, KernelIsa isa,
                   FrameRecording::Impl* out) {
  out->recorded = true;
  out->options = RecordingOptions{rec.options().pixel_lights, rec.options().validate_culling, rec.options().validate_rate};
  out->width = rec.width();
  out->height = rec.height();
  out->tiles_x = rec.tilesX();
  out->tiles_y = rec.tilesY();
  out->workers = rec.workers();
  out->tiles.clear();
  for (const tileshade::TileRecord& t : rec.tiles()) out->tiles.push_back(publicTile(t));
  out->subtiles.clear();
  for (const tileshade::SubtileRecord& s : rec.subtiles()) out->subtiles.push_back(publicSubtile(s));
  out->pixel_lights.assign(rec.pixelLights().begin(), rec.pixelLights().end());
  out->errors.clear();
  for (const tileshade::CullingError& e : rec.cullingErrors()) out->errors.push_back(publicError(e));
  out->error_total = rec.cullingErrorTotal();
  out->subtiles_validated = rec.subtilesValidated();
  out->lights_validated = rec.lightsValidated();
  out->catalog = std::move(catalog);
  out->isa = isa;
}

const char* cullStageName(int stage) { return tileshade::cullStageName(stage); }
const char* resolutionName(RecordedResolution r) {
  return tileshade::resolutionName(tileshade::RecordedResolution(r));
}
const char* tilePhaseName(int phase) { return tileshade::tilePhaseName(phase); }

FrameRecording::FrameRecording() = default;
FrameRecording::~FrameRecording() = default;
FrameRecording::FrameRecording(FrameRecording&&) noexcept = default;
FrameRecording& FrameRecording::operator=(FrameRecording&&) noexcept = default;

bool FrameRecording::empty() const { return !data(impl_).recorded; }
const RecordingOptions& FrameRecording::options() const { return data(impl_).options; }
int FrameRecording::width() const { return data(impl_).width; }
int FrameRecording::height() const { return data(impl_).height; }
int FrameRecording::tilesX() const { return data(impl_).tiles_x; }
int FrameRecording::tilesY() const { return data(impl_).tiles_y; }
int FrameRecording::workers() const { return data(impl_).workers; }
std::span<const TileRecord> FrameRecording::tiles() const { return data(impl_).tiles; }
const TileRecord& FrameRecording::tile(int t) const { return data(impl_).tiles[size_t(t)]; }
std::span<const SubtileRecord> FrameRecording::subtiles() const { return data(impl_).subtiles; }
const SubtileRecord& FrameRecording::subtile(int t, int s) const {
  return data(impl_).subtiles[size_t(t) * 8 + size_t(s)];
}
std::span<const uint16_t> FrameRecording::pixelLights() const { return data(impl_).pixel_lights; }
std::span<const CullingError> FrameRecording::cullingErrors() const { return data(impl_).errors; }
uint64_t FrameRecording::cullingErrorTotal() const { return data(impl_).error_total; }
uint64_t FrameRecording::subtilesValidated() const { return data(impl_).subtiles_validated; }
uint64_t FrameRecording::lightsValidated() const { return data(impl_).lights_validated; }

void FrameRecording::locate(int x, int y, int tiles_x, int* tile, int* slot) {
  FrameRecorder::locate(x, y, tiles_x, tile, slot);
}

int64_t FrameRecording::kernelBytes(uint32_t key_bits) const {
  if (!impl_ || !impl_->catalog) return -1;
  const int e = impl_->catalog->find(PermutationKey{key_bits}, impl_->isa);
  return e < 0 ? -1 : int64_t(impl_->catalog->entries()[size_t(e)].info.code_size);
}

}  // namespace tileshade::api
