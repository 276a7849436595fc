// overlay_runtime/tile_debug_passes.cpp — what a worker records about a subtile when a
// FrameRecorder is attached: the pass's resolution, cache event and counters; the exact per-pixel
// light count; and --validate-culling's brute-force shading of every light the culling removed.
#include <algorithm>
#include <cstring>

#include "overlay_runtime/subtile_cull.h"
#include "overlay_runtime/tile_worker.h"

namespace tileshade {

namespace {
uint32_t clamp32(uint64_t v) { return uint32_t(std::min<uint64_t>(v, 0xFFFFFFFFu)); }

RecordedResolution recorded(const KernelChoice& c) {
  switch (c.resolution) {
    case KernelResolution::Exact: return RecordedResolution::Exact;
    case KernelResolution::Superset:
      return c.resident_substitute ? RecordedResolution::ResidentSubstitute : RecordedResolution::Superset;
    case KernelResolution::Uber: return RecordedResolution::Uber;
  }
  return RecordedResolution::Uber;
}
}  // namespace

void TileWorker::recordSubtilePass(const PreparedSubtile& p, const KernelChoice& choice,
                                   const ts_KernelCounters& before, uint64_t shade_ns) {
  SubtileRecord& r = recorder_->subtile(tile_index_, p.subtile);
  ++r.passes;
  if (p.pass & TS_PASS_FIRST) r.run_key = choice.run_key;  // the key's kernel (first pass, like key)
  r.resolution = std::max(r.resolution, recorded(choice));  // the worst over passes
  r.cache = std::max(r.cache, choice.cache);
  r.evictions = uint16_t(std::min<uint32_t>(uint32_t(r.evictions) + choice.evictions, 0xFFFF));
  const uint64_t tested = counters_.light_quads_tested - before.light_quads_tested;
  const uint64_t skipped = counters_.light_quads_att_skipped - before.light_quads_att_skipped;
  r.light_quads_tested += clamp32(tested);
  r.lit_light_quads += clamp32(tested - skipped);
  r.lit_light_pixels += clamp32(counters_.lit_light_pixels - before.lit_light_pixels);
  r.specular_light_quads += clamp32(counters_.light_quads_specular - before.light_quads_specular);
  r.lobe_skipped_light_quads += clamp32(counters_.light_quads_lobe_skipped - before.light_quads_lobe_skipped);
  r.quads_shaded += clamp32(counters_.quads_shaded - before.quads_shaded);
  r.quads_sky_skipped += clamp32(counters_.quads_sky_skipped - before.quads_sky_skipped);
  r.shade_ns += clamp32(shade_ns);
}

void TileWorker::runIsolated(ts_KernelEntry entry, const ts_SubtileJob& job, const ts_Light* const lights[TS_LIGHT_TYPES],
                             const uint16_t* const lists[TS_LIGHT_TYPES], const uint32_t count[TS_LIGHT_TYPES],
                             const float (*planes)[4]) {
  ts_SubtileJob j = job;
  ts_KernelCounters ignored{};
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    j.lights[t] = lights[t];
    j.list[t] = lists[t];
    j.count[t] = count[t];
  }
  j.planes = planes;
  j.pass = 0;  // neither first (no ambient/emission) nor last (no fp16 store): the sum stays in accum
  j.accum = debug_accum_.data();
  j.counters = &ignored;
  entry(&j);
}

// Each light of the pass's lists alone, through the kernel that shaded the subtile, from a zero
// accumulator: a pixel's channel is non-zero exactly when that light's contribution there is.
void TileWorker::countPixelLights(const PreparedSubtile& p, ts_KernelEntry entry, const ts_SubtileJob& job) {
  const SubtileScan& sc = scans_[p.subtile];
  std::vector<uint16_t>& counts = recorder_->pixelLights();
  const int frame_width = recorder_->width();
  for (int t = 0; t < TS_LIGHT_TYPES; ++t)
    for (uint32_t i = 0; i < p.count[t]; ++i) {
      const ts_Light* lights[TS_LIGHT_TYPES] = {job.lights[0], job.lights[1], job.lights[2]};
      const uint16_t* lists[TS_LIGHT_TYPES] = {job.list[0], job.list[1], job.list[2]};
      uint32_t count[TS_LIGHT_TYPES] = {0, 0, 0};
      lists[t] = job.list[t] + i;
      count[t] = 1;
      runIsolated(entry, job, lights, lists, count, job.planes);
      float* a = debug_accum_.data();
      for (int y = 0; y < int(TS_SUBTILE_H); ++y)
        for (int x = 0; x < int(TS_SUBTILE_W); ++x) {
          const size_t k = size_t(y) * TS_SUBTILE_W + size_t(x);
          const bool lit = a[k] != 0.0f || a[k + TS_SUBTILE_PIXELS] != 0.0f || a[k + 2 * TS_SUBTILE_PIXELS] != 0.0f;
          if (lit && x < sc.width && y < sc.height) {
            uint16_t& c = counts[size_t(sc.y0 + y) * size_t(frame_width) + size_t(sc.x0 + x)];
            if (c < 0xFFFF) ++c;
          }
        }
      std::fill(debug_accum_.begin(), debug_accum_.end(), 0.0f);
    }
}

// Every light some stage removed from this subtile (on its first pass also those removed by the
// camera and tile culls), copied with its clip planes and shaded together by the übershader from
// a zero accumulator. Contributions are sums of non-negative terms, so an all-zero result proves
// each is exactly zero; otherwise each light is shaded alone to name the culprits.
void TileWorker::validateCulling(const PreparedSubtile& p, const ts_SubtileJob& job) {
  const RenderOptions& opt = *ctx_->options;
  const int s = p.subtile;
  SubtileScan& sc = scans_[s];
  const uint32_t* planes_in[TS_GBUFFER_PLANES];
  for (int pl = 0; pl < TS_GBUFFER_PLANES; ++pl) planes_in[pl] = store_.gbufferPlane(pl);
  debug_planes_.clear();
  auto take = [&](const FrameLight& f, uint8_t stage) {
    ts_Light k;
    float rebased[4][4];
    lightForTile(f, origin_d_, &k, rebased);  // relative to the tile origin, as the kernel reads
    k.plane_base = uint32_t(debug_planes_.size());
    for (int i = 0; i < f.num_planes; ++i)
      debug_planes_.push_back({rebased[i][0], rebased[i][1], rebased[i][2], rebased[i][3]});
    debug_lights_[f.type].push_back(k);
    debug_file_index_[f.type].push_back(f.file_index);
    debug_stage_[f.type].push_back(stage);
  };
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    debug_lights_[t].clear();
    debug_file_index_[t].clear();
    debug_stage_[t].clear();
  }
  for (size_t i = p.begin; i < p.end; ++i) {
    bool needs_planes = false, needs_stencil = false;
    const int stage = subtileCullStage(*tile_list_[i], opt.cull, ctx_->cone_test, planes_in, s & 1, s >> 1, sc, &needs_planes, &needs_stencil);
    if (stage != kCullStages) take(*tile_list_[i], uint8_t(stage));
  }
  if ((p.pass & TS_PASS_FIRST) && ctx_->all_lights)
    for (int t = 0; t < TS_LIGHT_TYPES; ++t)
      for (const FrameLight& f : ctx_->all_lights->lights[t])
        if (f.file_index >= in_tile_.size() || !in_tile_[f.file_index])
          take(f, (*ctx_->visible)[f.file_index] ? kStageTile : kStageCamera);

  const ts_KernelEntry uber = uberKernel(opt.isa, opt.specular_sg, opt.kernel_math);
  const ts_Light* lights[TS_LIGHT_TYPES];
  const uint16_t* lists[TS_LIGHT_TYPES];
  uint32_t count[TS_LIGHT_TYPES];
  uint64_t removed = 0;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    lights[t] = debug_lights_[t].data();
    lists[t] = debug_iota_.data();
    count[t] = uint32_t(debug_lights_[t].size());
    removed += count[t];
  }
  recorder_->countValidated(removed, (p.pass & TS_PASS_FIRST) != 0);
  if (removed == 0) return;
  const auto planes = reinterpret_cast<const float(*)[4]>(debug_planes_.data());
  // Returns the first in-frame pixel with a non-zero channel (and zeroes the accumulator).
  auto firstLit = [&](int* px, int* py, float* value) {
    bool found = false;
    float* a = debug_accum_.data();
    for (int y = 0; y < int(TS_SUBTILE_H) && !found; ++y)
      for (int x = 0; x < int(TS_SUBTILE_W) && !found; ++x) {
        const size_t k = size_t(y) * TS_SUBTILE_W + size_t(x);
        const float v = std::max({a[k], a[k + TS_SUBTILE_PIXELS], a[k + 2 * TS_SUBTILE_PIXELS]});
        if ((a[k] != 0.0f || a[k + TS_SUBTILE_PIXELS] != 0.0f || a[k + 2 * TS_SUBTILE_PIXELS] != 0.0f) &&
            x < sc.width && y < sc.height) {
          *px = sc.x0 + x;
          *py = sc.y0 + y;
          *value = v;
          found = true;
        }
      }
    std::fill(debug_accum_.begin(), debug_accum_.end(), 0.0f);
    return found;
  };
  int px = 0, py = 0;
  float value = 0;
  runIsolated(uber, job, lights, lists, count, planes);
  if (!firstLit(&px, &py, &value)) return;
  SubtileRecord& rec = recorder_->subtile(tile_index_, s);
  for (int t = 0; t < TS_LIGHT_TYPES; ++t)
    for (size_t j = 0; j < debug_lights_[t].size(); ++j) {
      const ts_Light* one[TS_LIGHT_TYPES] = {nullptr, nullptr, nullptr};
      const uint16_t* one_list[TS_LIGHT_TYPES] = {debug_iota_.data(), debug_iota_.data(), debug_iota_.data()};
      uint32_t one_count[TS_LIGHT_TYPES] = {0, 0, 0};
      one[t] = &debug_lights_[t][j];
      one_count[t] = 1;
      runIsolated(uber, job, one, one_list, one_count, planes);
      if (!firstLit(&px, &py, &value)) continue;
      if (rec.culling_errors < 0xFFFF) ++rec.culling_errors;
      recorder_->addCullingError(CullingError{tile_index_, s, debug_file_index_[t][j], debug_stage_[t][j], px, py, value});
    }
}

}  // namespace tileshade
