// overlay_runtime/tile_passes.cpp — a tile's light passes: copy lights into the local store, cull
// them per subtile, classify, and run the chosen kernel on each subtile.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>

#include "overlay_runtime/subtile_classifier.h"
#include "overlay_runtime/tile_worker.h"

namespace tileshade {

namespace {
using Clock = std::chrono::steady_clock;
uint64_t nsSince(Clock::time_point t0) {
  return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
}
}  // namespace

// The tile list is in frame order (points, then spots, then lines). A pass takes the next
// contiguous run that fits the local store, so passes in sequence add every light in exactly
// the order a single pass would: the sum, and so the image, does not depend on the capacity.
// The accumulator holds one subtile, so a multi-pass tile runs all passes of one subtile before
// the next (reloading runs into the local store as needed; rare, and cheap next to shading).
void TileWorker::shadePasses(int tile_x0, int tile_y0) {
  (void)tile_x0;
  (void)tile_y0;
  const LocalStoreMap& map = store_.map();
  const size_t n = tile_list_.size();
  chunk_ends_.clear();
  size_t begin = 0;
  do {
    size_t end = begin;
    uint32_t planes_used = 0;
    while (end < n && end - begin < map.light_capacity &&
           planes_used + uint32_t(tile_list_[end]->num_planes) <= map.plane_capacity)
      planes_used += uint32_t(tile_list_[end++]->num_planes);
    if (end == begin && begin < n) ++end;  // a single light always fits (4 planes <= capacity)
    chunk_ends_.push_back(end);
    begin = end;
  } while (begin < n);
  stats_.tile_passes += chunk_ends_.size();

  size_t loaded = SIZE_MAX;
  auto load = [&](size_t c) {
    if (loaded == c) return;
    loaded = c;
    const size_t b = c == 0 ? 0 : chunk_ends_[c - 1], e = chunk_ends_[c];
    ts_Light* lights = store_.lights();
    float(*planes)[4] = store_.planes();
    uint32_t used = 0;
    for (size_t i = b; i < e; ++i) {
      const FrameLight& f = *tile_list_[i];
      ts_Light& k = lights[i - b];
      k = f.kernel;
      k.plane_base = used;
      // Rebased on the tile's origin in double: the kernel's positions are relative to it.
      const glm::dvec3 pos = f.position_d - origin_d_;
      for (int j = 0; j < 3; ++j) k.pos[j] = float(pos[j]);
      for (int p = 0; p < f.num_planes; ++p, ++used) {
        const glm::vec4& pl = f.planes[size_t(p)];
        const double d = f.plane_offset_d[size_t(p)] + glm::dot(glm::dvec3(glm::vec3(pl)), origin_d_);
        const float rebased[4] = {pl.x, pl.y, pl.z, float(std::clamp(d, -1e30, 1e30))};
        std::memcpy(planes[used], rebased, sizeof rebased);
      }
    }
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

void TileWorker::prepareSubtilePass(int s, size_t begin, size_t end, uint32_t pass, PreparedSubtile* out) {
  const RenderOptions& opt = *ctx_->options;
  SubtileScan& sc = scans_[s];
  auto t0 = Clock::now();
  const uint32_t* planes_in[TS_GBUFFER_PLANES];
  for (int p = 0; p < TS_GBUFFER_PLANES; ++p) planes_in[p] = store_.gbufferPlane(p);
  if (pass & TS_PASS_FIRST) ++stats_.subtiles;

  // Subtile culling: bounds, then (full culling) clip planes, stencil masks and the normal cone.
  uint16_t* list = store_.list(s);
  SubtileLightSummary sum;
  uint32_t cursor = 0;
  uint32_t type_first[TS_LIGHT_TYPES] = {0, 0, 0}, list_first[TS_LIGHT_TYPES] = {0, 0, 0};
  size_t i = begin;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    type_first[t] = uint32_t(i - begin);
    list_first[t] = cursor;
    for (; i < end && tile_list_[i]->type == t; ++i) {
      const FrameLight& f = *tile_list_[i];
      if (opt.cull >= CullMode::Subtile &&
          !(f.overlapsRect(sc.x0, sc.y0, sc.x0 + sc.width, sc.y0 + sc.height) && lightTouchesRegion(f, sc.bounds)))
        continue;
      bool needs_planes = f.num_planes > 0, needs_stencil = f.stencil_mask != 0;
      if (opt.cull == CullMode::Full) {
        if (needs_planes) {
          const PlaneCoverage cov = clipPlaneCoverage(f, sc.bounds);
          if (cov == PlaneCoverage::AllOutside) {
            ++stats_.culled_by_clip_planes;
            continue;
          }
          needs_planes = cov == PlaneCoverage::Partial;
        }
        if (needs_stencil) {
          if (!sc.stencilAnyMatch(f.stencil_mask)) {
            ++stats_.culled_by_stencil;
            continue;
          }
          needs_stencil = !sc.stencilAllMatch(f.stencil_mask);
        }
        if (!sc.back_lit && lightBehindNormalCone(f, subtileCone(planes_in, s & 1, s >> 1, &sc), sc.bounds)) {
          ++stats_.culled_by_normal_cone;
          continue;
        }
      }
      list[cursor++] = uint16_t(i - begin - type_first[t]);
      ++sum.count[t];
      sum.diffuse_only |= f.diffuse_only;
      sum.specular |= !f.diffuse_only;
      sum.clip_planes |= needs_planes;
      sum.stencil |= needs_stencil;
    }
  }
  const PermutationKey key = canonicalize(classifySubtile(sc, sum, opt.specular_sg));
  if (pass & TS_PASS_FIRST) ++key_counts_[key.bits & 0xFFFFu];  // per subtile, not per light pass
  stats_.subtile_light_refs += cursor;
  stats_.max_subtile_lights = std::max<uint64_t>(stats_.max_subtile_lights, cursor);
  out->subtile = s;
  out->pass = pass;
  out->key = key;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    out->type_first[t] = type_first[t];
    out->list_first[t] = list_first[t];
    out->count[t] = sum.count[t];
  }
  stats_.cull_subtile_ns += nsSince(t0);
}

void TileWorker::executeSubtilePass(const PreparedSubtile& p) {
  const RenderOptions& opt = *ctx_->options;
  const int s = p.subtile;
  const SubtileScan& sc = scans_[s];
  auto t0 = Clock::now();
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
  choice.entry(&job);
  ++stats_.kernel_calls;
  stats_.shade_ns += nsSince(t0);
}

}  // namespace tileshade
