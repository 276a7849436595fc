// api/renderer.cpp — the public Renderer over the runtime's FrameRenderer (and, in Reference
// mode, the scalar reference shader): option mapping, view checks, statistics, recording.
#include "tileshade/renderer.h"

#include <atomic>

#include "api/catalog_impl.h"
#include "api/frame_recording_impl.h"
#include "api/light_conversion.h"
#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/optimisations.h"
#include "overlay_runtime/stats_json.h"
#include "reference/reference_shader.h"
#include "scene/worker_count.h"

namespace tileshade::api {

namespace {

CullMode runtimeCulling(Culling c) {
  switch (c) {
    case Culling::None: return CullMode::None;
    case Culling::Tile: return CullMode::Tile;
    case Culling::Subtile: return CullMode::Subtile;
    default: return CullMode::Full;
  }
}

bool checkGBuffer(const GBufferView& g, std::string* error) {
  if (g.width < 1 || g.height < 1 || g.width > kMaxDimension || g.height > kMaxDimension ||
      int64_t(g.width) * g.height > kMaxPixels) {
    *error = "G-buffer view: size " + std::to_string(g.width) + "x" + std::to_string(g.height) +
             " is not 1.." + std::to_string(kMaxDimension) + " per side and at most " + std::to_string(kMaxPixels) +
             " pixels";
    return false;
  }
  if (g.row_stride != 0 && g.row_stride < size_t(g.width)) {
    *error = "G-buffer view: row_stride " + std::to_string(g.row_stride) + " is less than the width " +
             std::to_string(g.width);
    return false;
  }
  for (int p = 0; p < 5; ++p)
    if (!g.planes[p]) {
      *error = "G-buffer view: plane " + std::to_string(p) + " is null";
      return false;
    }
  return true;
}

bool checkOutput(const OutputView& o, const GBufferView& g, std::string* error) {
  if (!o.rgba || o.width != g.width || o.height != g.height || (o.row_stride != 0 && o.row_stride < size_t(o.width))) {
    *error = "output view: " + std::string(!o.rgba ? "rgba is null" : "must be " + std::to_string(g.width) + "x" +
                                                                          std::to_string(g.height) +
                                                                          " (the G-buffer's size) with row_stride 0 "
                                                                          "or >= the width");
    return false;
  }
  return true;
}

tileshade::GBufferView runtimeView(const GBufferView& g) {
  tileshade::GBufferView v;
  v.width = g.width;
  v.height = g.height;
  for (int p = 0; p < 5; ++p) v.planes[p] = g.planes[p];
  v.row_stride = g.row_stride ? g.row_stride : size_t(g.width);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      v.camera.world_to_camera[c][r] = g.camera.world_to_camera[c * 4 + r];
      v.camera.world_to_ndc[c][r] = g.camera.world_to_ndc[c * 4 + r];
    }
  v.irradiance_scale = g.irradiance_scale;
  return v;
}

RenderStatistics publicStatistics(const FrameStats& s) {
  RenderStatistics r;
  r.frame_seconds = s.frame_seconds;
  r.setup_seconds = s.setup_seconds;
  r.workers = s.workers;
  r.isa = isaName(s.isa);
  r.lights_in_list = s.lights_in_file;
  r.lights_visible = s.lights_visible;
  r.tiles = s.tiles;
  r.subtiles = s.subtiles;
  r.quads_shaded = s.quads_shaded;
  r.lit_light_pixels = s.lit_light_pixels;
  r.kernel_calls = s.kernel_calls;
  r.kernel_calls_permutation = s.calls_permutation;
  r.kernel_calls_ubershader = s.calls_uber;
  r.distinct_keys = s.subtiles_per_key.size();
  r.overlay_hits = s.overlay.hits;
  r.overlay_misses = s.overlay.misses;
  r.overlay_evictions = s.overlay.evictions;
  r.overlay_bytes_loaded = s.overlay.bytes_loaded;
  r.overlay_resident_substitutes = s.overlay.resident_substitutes;
  r.catalog_generation = s.catalog_generation;
  return r;
}

/// The G-buffer planes as the reference shader reads them (one copy, rows packed).
void copyGBuffer(const GBufferView& g, GBuffer* out) {
  out->resize(g.width, g.height);
  std::vector<uint32_t>* planes[5] = {&out->gb0, &out->gb1, &out->gb2, &out->gb3, &out->z};
  const size_t stride = g.row_stride ? g.row_stride : size_t(g.width);
  for (int p = 0; p < 5; ++p)
    for (int y = 0; y < g.height; ++y)
      std::copy_n(g.planes[p] + size_t(y) * stride, size_t(g.width), planes[p]->data() + size_t(y) * size_t(g.width));
  out->camera = runtimeView(g).camera;
  out->irradiance_scale = g.irradiance_scale;
}

}  // namespace

struct Renderer::Impl {
  std::unique_ptr<FrameRenderer> frames;  ///< null in Reference mode
  RenderOptions options;                  ///< what `frames` was created with
  LightList lights;                       ///< reused every frame (no allocation once large enough)
  FrameStats last;                        ///< of the last successful frame
  bool rendered = false;
  std::atomic<uint64_t> next_generation{1};
  std::unique_ptr<FrameRecorder> recorder;  ///< RendererOptions::record
  FrameRecording recording;                 ///< the last frame's, copied from `recorder`
  // Reference mode:
  bool reference = false;
  ReferenceOptions reference_options;
  ReferenceStats reference_last;
  GBuffer reference_gbuffer;  ///< the view's planes (reused)
  HdrImage reference_image;

  bool renderReference(const GBufferView& gbuffer, const OutputView& output, RenderStatistics* statistics,
                       std::string* error);
};

namespace {

/// The runtime options the public ones map to (with the catalog for Permutations); false with
/// *error when one is out of range.
bool runtimeOptions(const RendererOptions& in, const Catalog& catalog, RenderOptions* out, std::string* error) {
  RenderOptions& o = *out;
  o.mode = in.kernels == KernelMode::Permutations ? RenderMode::Perm : RenderMode::Uber;
  o.specular_sg = in.specular == Specular::SphericalGaussian;
  if (in.workers < 0 || in.workers > 256) {
    *error = "workers must be 0 (one per hardware thread) .. 256 (got " + std::to_string(in.workers) + ")";
    return false;
  }
  if (in.disabled_optimisations & ~uint32_t(kAllOptimisations)) {
    *error = "disabled_optimisations has unknown bits (" + std::to_string(in.disabled_optimisations) + ")";
    return false;
  }
  if (!(in.resident_slack >= -1.0f && in.resident_slack <= 100.0f)) {
    *error = "resident_slack must be in [-1, 100] (got " + std::to_string(in.resident_slack) + ")";
    return false;
  }
  if (!(in.attenuation_cutoff >= 0.0 && in.attenuation_cutoff <= 1.0)) {
    *error = "attenuation_cutoff must be in [0, 1] (got " + std::to_string(in.attenuation_cutoff) + ")";
    return false;
  }
  if (!(in.normal_cone_max_nl >= 0.0 && in.normal_cone_max_nl < 1.0)) {
    *error = "normal_cone_max_nl must be in [0, 1) (got " + std::to_string(in.normal_cone_max_nl) + ")";
    return false;
  }
  if (in.kernels == KernelMode::Reference && (in.attenuation_cutoff != 0.0 || in.normal_cone_max_nl != 0.0)) {
    *error = "attenuation_cutoff and normal_cone_max_nl approximate the tile pipeline; the reference stays exact";
    return false;
  }
  o.attenuation_cutoff = in.attenuation_cutoff;
  o.normal_cone_max_nl = in.normal_cone_max_nl;
  o.workers = in.workers;
  o.isa_forced = !in.isa.empty();
  if (o.isa_forced && !parseIsa(in.isa, &o.isa)) {
    *error = "unknown ISA '" + in.isa + "' (" + isaNameList() + ")";
    return false;
  }
  if (in.local_store_bytes) o.local_store_bytes = in.local_store_bytes;
  o.overlay_bytes = in.overlay_bytes;
  if (in.tile_light_capacity) o.tile_light_capacity = in.tile_light_capacity;
  o.strict = in.strict;
  o.cull = runtimeCulling(in.culling);
  disableOptimisations(in.disabled_optimisations, &o);
  o.eviction = in.eviction == Eviction::FlushAll ? EvictionPolicy::FlushAll : EvictionPolicy::Lru;
  o.group_by_key = in.group_by_key;
  o.resident_slack = in.resident_slack;
  if (o.mode == RenderMode::Perm) o.catalog = runtimeCatalog(catalog);
  return true;
}

}  // namespace

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

std::unique_ptr<Renderer> Renderer::create(const RendererOptions& options, const Catalog& catalog, std::string* error) {
  RenderOptions o;
  if (!runtimeOptions(options, catalog, &o, error)) return nullptr;
  auto impl = std::make_unique<Renderer::Impl>();
  if (options.kernels == KernelMode::Reference) {
    if (options.record) {
      *error = "record needs the tile pipeline (KernelMode::Permutations or Ubershader); the reference has no tiles";
      return nullptr;
    }
    impl->reference = true;
    impl->reference_options.specular = o.specular_sg ? SpecularModel::SphericalGaussian : SpecularModel::Exact;
    impl->reference_options.workers = o.workers;
    impl->options = o;
    return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
  }
  if (options.record) {
    const RecordingOptions& r = options.recording;
    if (!(r.validate_rate > 0.0 && r.validate_rate <= 1.0)) {
      *error = "recording.validate_rate must be in (0, 1] (got " + std::to_string(r.validate_rate) + ")";
      return nullptr;
    }
    impl->recorder = std::make_unique<FrameRecorder>(
        FrameRecorder::Options{r.pixel_lights, r.validate_culling, r.validate_rate});
    o.recorder = impl->recorder.get();
  }
  if (o.mode == RenderMode::Perm && catalog.impl_->catalog->entries().empty()) {
    *error = "the catalog holds no blobs (Catalog::embedded() of an executable without tileshade_add_permutations(), "
             "or an empty directory): use KernelMode::Ubershader or give a catalog";
    return nullptr;
  }
  impl->frames = FrameRenderer::create(o, error);
  if (!impl->frames) return nullptr;
  impl->options = o;
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

bool Renderer::Impl::renderReference(const GBufferView& gbuffer, const OutputView& output,
                                     RenderStatistics* statistics, std::string* error) {
  copyGBuffer(gbuffer, &reference_gbuffer);
  ReferenceStats rs;
  if (!tileshade::renderReference(reference_gbuffer, lights, reference_options, &reference_image, &rs, error))
    return false;
  const size_t stride = output.row_stride ? output.row_stride : size_t(output.width);
  for (int y = 0; y < output.height; ++y)
    std::copy_n(reference_image.rgba.data() + size_t(y) * size_t(output.width) * 4, size_t(output.width) * 4,
                output.rgba + size_t(y) * stride * 4);
  reference_last = rs;
  rendered = true;
  if (statistics) {
    *statistics = RenderStatistics{};
    statistics->frame_seconds = rs.seconds;
    statistics->workers = workerCount(reference_options.workers);
    statistics->lights_in_list = lights.lights.size();
    statistics->lit_light_pixels = rs.lit_light_pixels;
    statistics->sky_pixels = rs.sky_pixels;
    statistics->unknown_material_pixels = rs.unknown_material_pixels;
  }
  return true;
}

bool Renderer::render(const GBufferView& gbuffer, std::span<const Light> lights, const OutputView& output,
                      RenderStatistics* statistics, std::string* error) {
  if (!checkGBuffer(gbuffer, error) || !checkOutput(output, gbuffer, error)) return false;
  if (!convertLights(lights, &impl_->lights, error)) return false;
  if (impl_->reference) return impl_->renderReference(gbuffer, output, statistics, error);
  const HdrImageView out{output.rgba, output.width, output.height,
                         output.row_stride ? output.row_stride : size_t(output.width)};
  FrameStats fs;
  if (!impl_->frames->renderView(runtimeView(gbuffer), impl_->lights, out, &fs, error)) return false;
  impl_->last = std::move(fs);
  impl_->rendered = true;
  if (impl_->recorder) {
    if (!impl_->recording.impl_) impl_->recording.impl_ = std::make_unique<FrameRecording::Impl>();
    copyRecording(*impl_->recorder, impl_->options.mode == RenderMode::Perm ? impl_->options.catalog : nullptr,
                  impl_->last.isa, impl_->recording.impl_.get());
  }
  if (statistics) *statistics = publicStatistics(impl_->last);
  return true;
}

std::string Renderer::statisticsJson() const {
  if (!impl_->rendered) return "{}";
  if (impl_->reference) {
    const ReferenceStats& rs = impl_->reference_last;
    const nlohmann::json j = {{"frame_seconds", rs.seconds},
                              {"workers", workerCount(impl_->reference_options.workers)},
                              {"work",
                               {{"lit_light_pixels", rs.lit_light_pixels},
                                {"sky_pixels", rs.sky_pixels},
                                {"unknown_material_pixels", rs.unknown_material_pixels}}}};
    return j.dump(2);
  }
  nlohmann::json j = frameStatsToJson(impl_->last);
  // The opt-in approximations this frame was rendered with (0: exact), so a stats file says so.
  j["approximations"] = {{"attenuation_cutoff", impl_->options.attenuation_cutoff},
                         {"normal_cone_max_nl", impl_->options.normal_cone_max_nl}};
  // ... and the optimisations switched off to measure them (tileshade/optimisations.def flags).
  j["disabled_optimisations"] = disabledOptimisationFlags(impl_->options);
  return j.dump(2);
}

const FrameRecording& Renderer::recording() const { return impl_->recording; }

bool Renderer::setCatalog(const Catalog& catalog, std::string* error) {
  return setCatalog(catalog, impl_->next_generation.fetch_add(1), error);
}

bool Renderer::setCatalog(const Catalog& catalog, uint64_t generation, std::string* error) {
  if (!impl_->frames) return *error = "setCatalog: a Reference renderer uses no catalog", false;
  return impl_->frames->setCatalog(catalog.impl_->catalog, generation, error);
}

const char* Renderer::isa() const { return impl_->frames ? isaName(impl_->frames->options().isa) : ""; }

std::vector<std::pair<uint32_t, uint64_t>> Renderer::subtilesPerKey() const {
  return {impl_->last.subtiles_per_key.begin(), impl_->last.subtiles_per_key.end()};
}

}  // namespace tileshade::api
