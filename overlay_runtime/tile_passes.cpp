// overlay_runtime/tile_passes.cpp — a tile's light passes: copy lights into the local store, cull
// them per subtile, classify, and run the chosen kernel on each subtile.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "overlay_runtime/subtile_classifier.h"
#include "overlay_runtime/subtile_cull.h"
#include "overlay_runtime/tile_worker.h"

namespace tileshade {

// The tile list is in frame order (points, then spots, then lines). A pass takes the next
// contiguous run that fits the local store, so passes in sequence add every light in exactly
// the order a single pass would: the sum, and so the image, does not depend on the capacity.
// The accumulator holds one subtile, so a multi-pass tile runs all passes of one subtile before
// the next (reloading runs into the local store as needed; rare, and cheap next to shading).
void TileWorker::shadePasses(int tile_x0, int tile_y0) {
  (void)tile_x0;
  (void)tile_y0;
  const size_t n = tile_list_.size();
  chunk_ends_.clear();
  size_t begin = 0;
  do {
    chunk_ends_.push_back(runEnd(nullptr, begin, n));
    begin = chunk_ends_.back();
  } while (begin < n);
  stats_.tile_passes += chunk_ends_.size();
  // Where each type's run ends (the list is sorted by type): found once per tile by binary
  // search, so the subtile loop can pass over a light its bounds stage removed unread.
  for (int t = 0; t < TS_LIGHT_TYPES; ++t)
    type_end_[t] = size_t(std::partition_point(tile_list_.begin(), tile_list_.end(),
                                               [t](const FrameLight* f) { return f->type <= t; }) -
                          tile_list_.begin());
  endSpan(&FrameStats::light_dma_ns);  // the list's passes and type runs, whichever path follows

  size_t loaded = SIZE_MAX;
  auto load = [&](size_t c) {
    if (loaded == c) return;
    loaded = c;
    copyRun(nullptr, c == 0 ? 0 : chunk_ends_[c - 1], chunk_ends_[c]);
    endSpan(&FrameStats::light_dma_ns);  // the copy
  };
  // One pass (the usual case): cull and classify all eight subtiles first, then run them grouped
  // by key, so one loaded permutation serves every subtile of its kind before the next is needed.
  if (chunk_ends_.size() == 1 && ctx_->options->group_by_key) {
    load(0);
    PreparedSubtile prepared[8];
    int count = 0;
    for (int s = 0; s < 8; ++s) {
      if (!scans_[s].any_geometry) {
        clearSubtileOutput(s);
        continue;
      }
      prepareSubtilePass(s, 0, chunk_ends_[0], TS_PASS_FIRST | TS_PASS_LAST, &prepared[count++]);
    }
    // Insertion sort by key (8 items; stable, no allocation).
    for (int i = 1; i < count; ++i)
      for (int j = i; j > 0 && prepared[j].key.bits < prepared[j - 1].key.bits; --j) std::swap(prepared[j], prepared[j - 1]);
    for (int i = 0; i < count; ++i) executeSubtilePass(prepared[i]);
    return;
  }
  if (chunk_ends_.size() > 1 && ctx_->options->subtile_passes) {
    shadeSubtilePasses();
    return;
  }
  for (int s = 0; s < 8; ++s) {
    if (!scans_[s].any_geometry) {
      clearSubtileOutput(s);
      continue;
    }
    for (size_t c = 0; c < chunk_ends_.size(); ++c) {
      load(c);
      const uint32_t pass = (c == 0 ? TS_PASS_FIRST : 0u) | (c + 1 == chunk_ends_.size() ? TS_PASS_LAST : 0u);
      runSubtilePass(s, c == 0 ? 0 : chunk_ends_[c - 1], chunk_ends_[c], pass);
    }
  }
}

size_t TileWorker::runEnd(const uint32_t* order, size_t b, size_t n) const {
  const LocalStoreMap& map = store_.map();
  size_t e = b;
  uint32_t planes_used = 0;
  for (; e < n && e - b < map.light_capacity; ++e) {
    const uint32_t planes = uint32_t(tile_list_[order ? order[e] : e]->num_planes);
    if (planes_used + planes > map.plane_capacity) break;
    planes_used += planes;
  }
  if (e == b && b < n) ++e;  // a single light always fits (4 planes <= capacity)
  return e;
}

void TileWorker::copyRun(const uint32_t* order, size_t b, size_t e) {
  ts_Light* lights = store_.lights();
  float(*planes)[4] = store_.planes();
  uint32_t used = 0;
  for (size_t j = b; j < e; ++j) {
    if (j + 8 < e) {  // the two lines the copy reads (FrameLight's lines 1 and 2), eight lights ahead
      const FrameLight* ahead = tile_list_[order ? order[j + 8] : j + 8];
      __builtin_prefetch(&ahead->kernel);
      __builtin_prefetch(&ahead->position_d);
    }
    const FrameLight& f = *tile_list_[order ? order[j] : j];
    ts_Light& k = lights[j - b];
    // Rebased on the tile's origin in double: the kernel's positions are relative to it.
    lightForTile(f, origin_d_, &k, planes + used);
    k.plane_base = used;
    used += uint32_t(f.num_planes);
  }
}

// Each subtile culls the whole tile list, then its kept lights (in frame order) are copied into
// the local store in runs that fit: the kernel adds the same lights in the same order as the
// tile's passes would, so the sums are the same; the key is the whole subtile's (a superset of
// each run's features, which gives the same bits).
void TileWorker::shadeSubtilePasses() {
  gathered_.resize(tile_list_.size());
  for (int s = 0; s < 8; ++s) {
    if (!scans_[s].any_geometry) {
      clearSubtileOutput(s);
      continue;
    }
    PreparedSubtile whole;
    prepareSubtilePass(s, 0, tile_list_.size(), TS_PASS_FIRST | TS_PASS_LAST, &whole, gathered_.data());
    size_t kept = 0;
    for (int t = 0; t < TS_LIGHT_TYPES; ++t) kept += whole.count[t];
    size_t b = 0;
    do {  // at least one run: a subtile that keeps no light still gets its ambient pass
      const size_t e = runEnd(gathered_.data(), b, kept);
      PreparedSubtile run = whole;  // the run's lists and copy: the phase light_dma
      run.pass = (b == 0 ? TS_PASS_FIRST : 0u) | (e == kept ? TS_PASS_LAST : 0u);
      // The tile-list range this pass culled (--validate-culling re-checks its removed lights):
      // the whole list on the first run, nothing after.
      run.begin = b == 0 ? 0 : tile_list_.size();
      run.end = tile_list_.size();
      // Each type's count from where its run of the tile list ends (gathered_ is in list order),
      // without reading the lights.
      for (int t = 0, j = int(b); t < TS_LIGHT_TYPES; ++t) {
        const int first = j;
        while (j < int(e) && gathered_[size_t(j)] < type_end_[t]) ++j;
        run.count[t] = uint32_t(j - first);
      }
      // Every light of the run is kept: each type's list is 0, 1, ... after its first light.
      uint16_t* list = store_.list(s);
      for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
        run.type_first[t] = run.list_first[t] = t == 0 ? 0u : run.type_first[t - 1] + run.count[t - 1];
        for (uint32_t i = 0; i < run.count[t]; ++i) list[run.type_first[t] + i] = uint16_t(i);
      }
      copyRun(gathered_.data(), b, e);
      endSpan(&FrameStats::light_dma_ns);
      executeSubtilePass(run);
      b = e;
    } while (b < kept);
  }
}

void TileWorker::clearSubtileOutput(int s) {
  ++stats_.subtiles_all_sky;
  uint16_t* out = store_.output() + (size_t(s >> 1) * TS_SUBTILE_H * TS_TILE_SIZE + size_t(s & 1) * TS_SUBTILE_W) * 4;
  for (uint32_t y = 0; y < TS_SUBTILE_H; ++y) std::memset(out + size_t(y) * TS_TILE_SIZE * 4, 0, TS_SUBTILE_W * 8);
}

void TileWorker::runSubtilePass(int s, size_t begin, size_t end, uint32_t pass) {
  PreparedSubtile prepared;
  prepareSubtilePass(s, begin, end, pass, &prepared);
  executeSubtilePass(prepared);
}

void TileWorker::prepareSubtilePass(int s, size_t begin, size_t end, uint32_t pass, PreparedSubtile* out,
                                    uint32_t* gathered) {
  const RenderOptions& opt = *ctx_->options;
  SubtileScan& sc = scans_[s];
  const uint32_t* planes_in[TS_GBUFFER_PLANES];
  for (int p = 0; p < TS_GBUFFER_PLANES; ++p) planes_in[p] = store_.gbufferPlane(p);
  if (pass & TS_PASS_FIRST) ++stats_.subtiles;

  // Subtile culling: bounds, then (full culling) clip planes, stencil masks and the normal cone.
  SubtileRecord* rec = recorder_ ? &recorder_->subtile(tile_index_, s) : nullptr;
  uint64_t culled_before[3] = {0, 0, 0};
  if (rec) culled_before[0] = stats_.culled_by_clip_planes, culled_before[1] = stats_.culled_by_stencil,
           culled_before[2] = stats_.culled_by_normal_cone;
  uint16_t* list = store_.list(s);
  // The bounds stage of the whole run at once (eight lights per instruction), when enabled.
  const bool batched = opt.batched_bounds && opt.cull >= CullMode::Subtile;
  if (batched) {
    bounds_kept_.resize(end - begin);
    bounds_batch_.touches(sc.bounds, sc.x0, sc.y0, sc.x0 + sc.width, sc.y0 + sc.height, begin, end,
                          bounds_kept_.data());
  }
  // Whether the normal-cone stage can remove a light here: asked once, when the first light that
  // reaches the stage comes (the cone is built on first use, as subtileCullStage would).
  int cone_may_cull = -1;
  auto coneMayCull = [&] {
    if (cone_may_cull < 0)
      cone_may_cull = opt.cull == CullMode::Full && ctx_->cone_test.enabled && !sc.back_lit &&
                      subtileCone(planes_in, s & 1, s >> 1, &sc, ctx_->cone_test.byte_box).usable;
    return cone_may_cull == 1;
  };
  SubtileLightSummary sum;
  uint32_t cursor = 0;
  uint32_t type_first[TS_LIGHT_TYPES] = {0, 0, 0}, list_first[TS_LIGHT_TYPES] = {0, 0, 0};
  size_t i = begin;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    type_first[t] = uint32_t(i - begin);
    list_first[t] = cursor;
    const size_t type_end = std::clamp(type_end_[t], begin, end);
    for (; i < type_end; ++i) {
      if (batched && !bounds_kept_[i - begin]) continue;  // removed by the bounds stage (unread)
      bool needs_planes = false, needs_stencil = false, diffuse_only = false, decided = false;
      const LightBoundsBatch::Traits* traits = batched ? &bounds_batch_.traits(i) : nullptr;
      if (traits && !(traits->flags & LightBoundsBatch::kHasClipPlanes)) {
        // No clip plane: subtileCullStage's stencil stage from the mask the batch holds, and where
        // no usable cone can remove it, the light is decided without reading its FrameLight (a
        // cache miss per light in long tile lists).
        if (stencilStageRemoves(traits->stencil_mask, opt.cull, sc, &needs_stencil)) {
          ++stats_.culled_by_stencil;
          ++stats_.subtile_lights_unread;
          continue;
        }
        decided = !coneMayCull();
        stats_.subtile_lights_unread += decided;
        diffuse_only = (traits->flags & LightBoundsBatch::kDiffuseOnly) != 0;
      }
      if (!decided) {
        const FrameLight& f = *tile_list_[i];
        switch (subtileCullStage(f, opt.cull, ctx_->cone_test, planes_in, s & 1, s >> 1, sc, &needs_planes,
                                 &needs_stencil, batched ? 1 : -1)) {
          case kStageBounds: continue;
          case kStageClipPlanes: ++stats_.culled_by_clip_planes; continue;
          case kStageStencil: ++stats_.culled_by_stencil; continue;
          case kStageNormalCone: ++stats_.culled_by_normal_cone; continue;
          default: break;
        }
        diffuse_only = f.diffuse_only;
      }
      if (gathered)
        gathered[cursor++] = uint32_t(i);
      else
        list[cursor++] = uint16_t(i - begin - type_first[t]);
      ++sum.count[t];
      sum.diffuse_only |= diffuse_only;
      sum.specular |= !diffuse_only;
      sum.clip_planes |= needs_planes;
      sum.stencil |= needs_stencil;
    }
  }
  const PermutationKey key = canonicalize(classifySubtile(sc, sum, opt.specular_sg));
  if (pass & TS_PASS_FIRST) {  // per subtile, not per light pass
    uint64_t& count = key_counts_[keyIndex(key)];
    if (count++ == 0) keys_seen_.push_back(keyIndex(key));
  }
  stats_.subtile_light_refs += cursor;
  stats_.max_subtile_lights = std::max<uint64_t>(stats_.max_subtile_lights, cursor);
  out->subtile = s;
  out->pass = pass;
  out->begin = begin;
  out->end = end;
  out->key = key;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    out->type_first[t] = type_first[t];
    out->list_first[t] = list_first[t];
    out->count[t] = sum.count[t];
  }
  const uint64_t ns = endSpan(&FrameStats::cull_subtile_ns);
  if (rec) {
    const uint32_t planes = uint32_t(stats_.culled_by_clip_planes - culled_before[0]);
    const uint32_t stencil = uint32_t(stats_.culled_by_stencil - culled_before[1]);
    const uint32_t cone = uint32_t(stats_.culled_by_normal_cone - culled_before[2]);
    if (pass & TS_PASS_FIRST) rec->lights[kStageCamera] = uint32_t(ctx_->lights_visible);
    rec->lights[kStageTile] += uint32_t(end - begin);
    rec->lights[kStageBounds] += cursor + planes + stencil + cone;
    rec->lights[kStageClipPlanes] += cursor + stencil + cone;
    rec->lights[kStageStencil] += cursor + cone;
    rec->lights[kStageNormalCone] += cursor;
    if (pass & TS_PASS_FIRST) rec->key = key.bits;  // as the stats count keys: the first pass's
    rec->cull_ns += uint32_t(std::min<uint64_t>(ns, 0xFFFFFFFFu));
    restartSpan();
  }
}

void TileWorker::executeSubtilePass(const PreparedSubtile& p) {
  const RenderOptions& opt = *ctx_->options;
  const int s = p.subtile;
  const SubtileScan& sc = scans_[s];
  const KernelChoice choice = resolver_->resolve(p.key);
  ts_SubtileJob job{};
  const size_t pix = size_t(s >> 1) * TS_SUBTILE_H * TS_TILE_SIZE + size_t(s & 1) * TS_SUBTILE_W;
  for (int pl = 0; pl < TS_GBUFFER_PLANES; ++pl) job.gbuffer[pl] = store_.gbufferPlane(pl) + pix;
  job.row_stride = TS_TILE_SIZE;
  job.pixel_x = uint32_t(sc.x0);
  job.pixel_y = uint32_t(sc.y0);
  job.options = opt.kernel_options;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    job.lights[t] = store_.lights() + p.type_first[t];
    job.list[t] = store_.list(s) + p.list_first[t];
    job.count[t] = p.count[t];
  }
  job.pass = p.pass;
  job.planes = store_.planes();
  job.frame = store_.frame();
  job.origin = &origin_;
  job.tables = store_.tables();
  job.accum = store_.accum();
  job.out_rgba = store_.output() + pix * 4;
  job.out_stride = TS_TILE_SIZE;
  job.counters = &counters_;
  const ts_KernelCounters before = counters_;
  choice.entry(&job);
  ++stats_.kernel_calls;
  const uint64_t ns = endSpan(&FrameStats::shade_ns);
  if (recorder_) {
    recordSubtilePass(p, choice, before, ns);
    const bool pixel_lights = recorder_->options().pixel_lights;
    const bool validate = recorder_->options().validate_culling && recorder_->sampledForValidation(tile_index_, s);
    restartSpan();  // the record's own work is in no phase
    if (pixel_lights || validate) {  // the debug passes: the tile's debug phase
      const Clock::time_point debug_start = reading_;
      if (pixel_lights) countPixelLights(p, choice.entry, job);
      if (validate) validateCulling(p, job);
      restartSpan();
      debug_ns_ += nsBetween(debug_start, reading_);
    }
  }
}

}  // namespace tileshade
