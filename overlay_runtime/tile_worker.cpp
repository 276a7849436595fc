// overlay_runtime/tile_worker.cpp — the per-tile pipeline of the talk, on one CPU worker.
#include "overlay_runtime/tile_worker.h"

#include <algorithm>
#include <cstring>

#include <immintrin.h>

#include "overlay_runtime/subtile_classifier.h"

namespace tileshade {

TileWorker::TileWorker(const LocalStoreMap& map, KernelResolver* resolver, int worker_index)
    : store_(map), resolver_(resolver), key_counts_(kKeySpace, 0), worker_index_(worker_index) {}

void TileWorker::beginFrame(const FrameContext& ctx) {
  ctx_ = &ctx;
  size_t total = 0;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) total += ctx.setup->lights[t].size();
  tile_list_.clear();
  tile_list_.reserve(total);
  chunk_ends_.clear();
  chunk_ends_.reserve(total + 1);
  bounds_batch_.reserve(total);
  bounds_batch_.transposed_gather = ctx.options->transposed_gather;
  bounds_kept_.reserve(total);
  for (const uint32_t k : keys_seen_) key_counts_[k] = 0;
  keys_seen_.clear();
  keys_seen_.reserve(std::min<size_t>(kKeySpace, size_t(ctx.tiles_x) * size_t(ctx.tiles_y) * 8));
  stats_ = FrameStats{};
  counters_ = ts_KernelCounters{};
  *store_.tables() = ctx.setup->tables;
  *store_.frame() = ctx.setup->constants;
  recorder_ = ctx.recorder;
  if (recorder_) {  // debug scratch, sized for the whole frame up front
    debug_accum_.assign(size_t(3) * TS_SUBTILE_PIXELS, 0.0f);
    const FrameSetup* all = ctx.all_lights ? ctx.all_lights : ctx.setup;
    size_t all_total = 0, planes = 0;
    for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
      all_total += all->lights[t].size();
      debug_lights_[t].reserve(all->lights[t].size());
      debug_file_index_[t].reserve(all->lights[t].size());
      debug_stage_[t].reserve(all->lights[t].size());
      for (const FrameLight& f : all->lights[t]) planes += size_t(f.num_planes);
    }
    debug_planes_.reserve(planes);
    debug_iota_.resize(std::max<size_t>(all_total, 1));
    for (size_t i = 0; i < debug_iota_.size(); ++i) debug_iota_[i] = uint16_t(std::min<size_t>(i, 0xFFFF));
    in_tile_.assign(ctx.setup->lights_in_file, 0);
  }
}

void TileWorker::endFrame() {
  stats_.quads_shaded += counters_.quads_shaded;
  stats_.quads_sky_skipped += counters_.quads_sky_skipped;
  stats_.light_quads_tested += counters_.light_quads_tested;
  stats_.light_quads_att_skipped += counters_.light_quads_att_skipped;
  stats_.lit_light_pixels += counters_.lit_light_pixels;
  stats_.light_quads_specular += counters_.light_quads_specular;
  stats_.light_quads_lobe_skipped += counters_.light_quads_lobe_skipped;
  counters_ = ts_KernelCounters{};
}

void TileWorker::dmaIn(int x0, int y0) {
  const GBufferView& g = ctx_->gbuffer;
  const int w = std::min(int(TS_TILE_SIZE), g.width - x0);
  const int h = std::min(int(TS_TILE_SIZE), g.height - y0);
  for (int p = 0; p < TS_GBUFFER_PLANES; ++p) {
    uint32_t* dst = store_.gbufferPlane(p);
    const uint32_t pad = p == TS_GBZ ? kSkyThreshold : 0u;  // outside the frame is sky
    for (int y = 0; y < int(TS_TILE_SIZE); ++y) {
      uint32_t* row = dst + size_t(y) * TS_TILE_SIZE;
      int copied = 0;
      if (y < h) {
        const uint32_t* src = g.planes[p] + size_t(y0 + y) * g.row_stride + size_t(x0);
        // A full row is a fixed-size copy the compiler inlines: no library call for each of the
        // tile's 320 rows (DMA in -24% against the library call, docs/performance.md section 9).
        if (w == int(TS_TILE_SIZE))
          std::memcpy(row, src, TS_TILE_SIZE * 4);
        else
          std::memcpy(row, src, size_t(w) * 4);
        copied = w;
      }
      std::fill(row + copied, row + TS_TILE_SIZE, pad);
    }
  }
}

void TileWorker::dmaOut(int x0, int y0) {
  const HdrImageView& out = ctx_->output;
  const int w = std::min(int(TS_TILE_SIZE), out.width - x0);
  const int h = std::min(int(TS_TILE_SIZE), out.height - y0);
  const uint16_t* src = store_.output();
  bool streamed = false;
  for (int y = 0; y < h; ++y) {
    uint16_t* dst = out.rgba + (size_t(y0 + y) * out.row_stride + size_t(x0)) * 4;
    const uint16_t* row = src + size_t(y) * TS_TILE_SIZE * 4;
    if (ctx_->options->stream_output && w == int(TS_TILE_SIZE) && (reinterpret_cast<uintptr_t>(dst) & 15u) == 0) {
      // The frame's image is written once and not read here again: streaming stores skip the read
      // of each destination line (write-allocate) and leave the caches to the G-buffer.
      for (size_t i = 0; i < TS_TILE_SIZE * 8; i += 16)
        _mm_stream_si128(reinterpret_cast<__m128i*>(reinterpret_cast<char*>(dst) + i),
                         _mm_loadu_si128(reinterpret_cast<const __m128i*>(reinterpret_cast<const char*>(row) + i)));
      streamed = true;
    } else {
      std::memcpy(dst, row, size_t(w) * 8);
    }
  }
  if (streamed) _mm_sfence();  // the tile's streamed lines are visible before the frame ends
}

// Frame lights -> tile list, in frame order, 16 at a time with the next batch prefetched (the
// talk's double-buffered DMA of light batches): the screen-rectangle test, then the exact
// volume tests. bounds == nullptr keeps every light.
void TileWorker::cullTile(const RegionBounds* bounds, int x0, int y0, int x1, int y1) {
  tile_list_.clear();
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    const std::vector<FrameLight>& lights = ctx_->setup->lights[t];
    const size_t n = lights.size();
    for (size_t b = 0; b < n; b += 16) {
      const size_t e = std::min(n, b + 16);
      for (size_t k = e; k < std::min(n, e + 16); ++k) __builtin_prefetch(&lights[k]);
      for (size_t k = b; k < e; ++k)
        if (!bounds || (lights[k].overlapsRect(x0, y0, x1, y1) && lightTouchesRegion(lights[k], *bounds)))
          tile_list_.push_back(&lights[k]);
    }
  }
}

// The same list from the tile's bin (every light in it passes the rectangle test): the exact
// volume tests only, in the same order, eight lanes at a time (batched_bounds) or 16 lights at a
// time with the next batch prefetched.
void TileWorker::cullTileFromBin(const RegionBounds& bounds, int tile, int x0, int y0, int x1, int y1) {
  tile_list_.clear();
  const TileLightBins& bins = *ctx_->bins;
  const uint32_t* b = bins.begin(tile);
  const uint32_t* e = bins.end(tile);
  stats_.bin_light_refs += size_t(e - b);
  if (ctx_->options->batched_bounds) {
    const size_t n = size_t(e - b);
    // The bin's lanes from the frame's compact inputs (32 bytes a light), not from a line of each
    // scattered FrameLight.
    bounds_batch_.assignGathered(bins.inputs(), bins.traits(), bins.lightsByIndex(), b, n);
    bounds_kept_.resize(n);
    bounds_batch_.touches(bounds, x0, y0, x1, y1, 0, n, bounds_kept_.data());
    const FrameLight* const* lights = bounds_batch_.lights();
    for (size_t i = 0; i < n; ++i)
      if (bounds_kept_[i]) {
        tile_list_.push_back(lights[i]);
        // The two lines the local-store copy reads next (FrameLight's lines 1 and 2), from memory
        // now: a bin's lights are scattered and the copy, eight ahead, is too short a distance.
        __builtin_prefetch(&lights[i]->kernel);
        __builtin_prefetch(&lights[i]->position_d);
      }
    if (ctx_->options->cull >= CullMode::Subtile)  // the subtile stage's batch, when it runs
      bounds_batch_.compact(bounds_kept_.data(), tile_list_.data());
    return;
  }
  for (const uint32_t* p = b; p < e; p += 16) {
    const uint32_t* q = std::min(e, p + 16);
    for (const uint32_t* k = q; k < std::min(e, q + 16); ++k) __builtin_prefetch(bins.light(*k));
    for (const uint32_t* k = p; k < q; ++k)
      if (lightTouchesRegion(*bins.light(*k), bounds)) tile_list_.push_back(bins.light(*k));
  }
}

void TileWorker::renderTile(int index) {
  const RenderOptions& opt = *ctx_->options;
  const int tx = index % ctx_->tiles_x, ty = index / ctx_->tiles_x;
  const int x0 = tx * int(TS_TILE_SIZE), y0 = ty * int(TS_TILE_SIZE);
  const GBufferView& g = ctx_->gbuffer;
  ++stats_.tiles;
  tile_index_ = index;
  debug_ns_ = 0;
  TileRecord* rec = recorder_ ? &recorder_->tile(index) : nullptr;
  const uint64_t passes_before = stats_.tile_passes, cull_before = stats_.cull_subtile_ns, shade_before = stats_.shade_ns,
                 light_dma_before = stats_.light_dma_ns;
  auto phase = [&](int p, Clock::time_point begin, uint64_t ns) {
    rec->phase_begin_ns[p] = recorder_->nsSinceOrigin(begin);
    rec->phase_ns[p] = ns;
  };
  // Each phase's time is taken once: the frame's timer and the tile's record get the same value.
  auto timed = [&](int p, uint64_t FrameStats::*timer) {
    const Clock::time_point begin = reading_;
    const uint64_t ns = endSpan(timer);
    if (rec) {
      phase(p, begin, ns);
      restartSpan();  // the record's own work is in no phase
    }
  };
  restartSpan();
  const Clock::time_point tile_start = reading_;
  dmaIn(x0, y0);
  timed(kPhaseDmaIn, &FrameStats::dma_in_ns);

  const uint32_t* planes[TS_GBUFFER_PLANES];
  for (int p = 0; p < TS_GBUFFER_PLANES; ++p) planes[p] = store_.gbufferPlane(p);
  bool any = false;
  uint32_t zmin = 0xFFFFFFFFu, zmax = 0;
  for (int s = 0; s < 8; ++s) {
    scanSubtile(planes, s & 1, s >> 1, x0, y0, g.width, g.height, ctx_->setup->camera, &scans_[s], !opt.vector_scan);
    if (scans_[s].any_geometry) {
      any = true;
      zmin = std::min(zmin, scans_[s].zmin);
      zmax = std::max(zmax, scans_[s].zmax);
    }
    stats_.unknown_material_pixels += scans_[s].unknown_material_pixels;
  }
  timed(kPhaseScan, &FrameStats::scan_ns);
  if (rec) {
    for (int s = 0; s < 8; ++s) recorder_->subtile(index, s).inside = scans_[s].width > 0 && scans_[s].height > 0;
    restartSpan();
  }

  if (any) {
    // The origin of the tile's positions: its centre at the nearest depth it holds.
    makeTileOrigin(ctx_->setup->camera, g.width, g.height, double(x0) + 0.5 * TS_TILE_SIZE,
                   double(y0) + 0.5 * TS_TILE_SIZE, zmin, &origin_, &origin_d_);
  }
  if (!any) {  // all sky: nothing to unpack, shade or pack
    ++stats_.tiles_all_sky;
    std::memset(store_.output(), 0, size_t(TS_TILE_SIZE) * TS_TILE_SIZE * 8);
  } else {
    if (opt.cull == CullMode::None) {
      cullTile(nullptr, 0, 0, 0, 0);
    } else {
      const int w = std::min(int(TS_TILE_SIZE), g.width - x0), h = std::min(int(TS_TILE_SIZE), g.height - y0);
      const RegionBounds tb = regionBounds(ctx_->setup->camera, g.width, g.height, x0, y0, x0 + w, y0 + h, zmin, zmax);
      if (ctx_->bins)
        cullTileFromBin(tb, index, x0, y0, x0 + w, y0 + h);
      else
        cullTile(&tb, x0, y0, x0 + w, y0 + h);
    }
    // The subtile stage's batch: the bin's, compacted by cullTileFromBin, or gathered here.
    if (opt.batched_bounds && opt.cull >= CullMode::Subtile && !ctx_->bins)
      bounds_batch_.assign(tile_list_.data(), tile_list_.size());
    stats_.tile_light_refs += tile_list_.size();
    stats_.max_tile_lights = std::max<uint64_t>(stats_.max_tile_lights, tile_list_.size());
    timed(kPhaseCullTile, &FrameStats::cull_tile_ns);
    if (rec) {
      rec->lights = uint32_t(tile_list_.size());
      if (recorder_->options().validate_culling)
        for (const FrameLight* f : tile_list_) in_tile_[f->file_index] = 1;
      restartSpan();
    }
    const Clock::time_point passes_start = reading_;
    shadePasses(x0, y0);
    if (rec) {
      phase(kPhaseLightDma, passes_start, stats_.light_dma_ns - light_dma_before);
      phase(kPhaseCullSubtile, passes_start, stats_.cull_subtile_ns - cull_before);
      phase(kPhaseShade, passes_start, stats_.shade_ns - shade_before);
      if (recorder_->options().validate_culling)
        for (const FrameLight* f : tile_list_) in_tile_[f->file_index] = 0;
      restartSpan();
    }
  }

  dmaOut(x0, y0);
  const Clock::time_point dma_out_begin = reading_;
  const uint64_t dma_out_ns = endSpan(&FrameStats::dma_out_ns);
  const Clock::time_point tile_end = reading_;
  if (rec) {
    phase(kPhaseDmaOut, dma_out_begin, dma_out_ns);
    rec->phase_ns[kPhaseDebug] = debug_ns_;
    rec->phase_begin_ns[kPhaseDebug] = rec->phase_begin_ns[kPhaseShade];
    rec->worker = worker_index_;
    rec->start_ns = recorder_->nsSinceOrigin(tile_start);
    rec->end_ns = recorder_->nsSinceOrigin(tile_end);
    rec->passes = uint32_t(stats_.tile_passes - passes_before);
    rec->all_sky = !any;
  }
}

}  // namespace tileshade
