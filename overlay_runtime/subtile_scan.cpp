// overlay_runtime/subtile_scan.cpp — per-subtile pixel scan (see subtile_scan.h).
#include "overlay_runtime/subtile_scan.h"

#include <immintrin.h>

#include <algorithm>

#include "master_shader/shading_constants.h"
#include "permutations/permutation_key.h"
#include "scene/gbuffer.h"

namespace tileshade {

namespace {
constexpr uint32_t kMaterialIds = materialIdCount();
static_assert(kMaterialIds == TS_MATERIAL_COUNT, "features.def's material ids and TS_MATERIAL_COUNT disagree");
struct MaterialBitTable {
  uint32_t bit[256];
  constexpr MaterialBitTable() : bit{} {
    for (uint32_t id = 0; id < 256; ++id) bit[id] = materialFeatureBit(id);
  }
};
constexpr MaterialBitTable kMaterialBitTable;
constexpr const uint32_t* kMaterialBitOfId = kMaterialBitTable.bit;
// For each 8-bit mask, the set (256 bits) of stencil values v with v & mask == 0: a pixel with such
// a value fails the mask, so every pixel matches iff the subtile's value set misses this set.
struct StencilMissTable {
  uint64_t bits[256][4];
  constexpr StencilMissTable() : bits{} {
    for (uint32_t mask = 0; mask < 256; ++mask)
      for (uint32_t v = 0; v < 256; ++v)
        if ((v & mask) == 0) bits[mask][v >> 6] |= uint64_t(1) << (v & 63);
  }
};
constexpr StencilMissTable kStencilMiss;
}  // namespace

// Some pixel has stencil & mask != 0 iff the OR of all stencils does.
bool SubtileScan::stencilAnyMatch(uint8_t mask) const { return (stencil_or & mask) != 0; }

bool SubtileScan::stencilAllMatch(uint8_t mask) const {
  if (stencil_and & mask) return true;  // a bit every live pixel has: all match (one value: exact)
  if (!stencils_ready) {  // the set of stencil values, built on first use (masked lights only)
    stencils_ready = true;
    // One byte per value, written without a branch or a read (sky pixels write the spare byte
    // 256), then packed to bits: no chain of read-modify-writes through one word.
    alignas(32) uint8_t seen[257] = {};
    for (int y = 0; y < height; ++y) {
      const uint32_t* row = stencil_plane + size_t(y) * TS_TILE_SIZE;
      for (int x = 0; x < width; ++x) {
        const uint32_t zw = row[x];
        seen[zw < kSkyThreshold ? (zw & 0xFFu) : 256u] = 1;
      }
    }
    for (int w = 0; w < 8; ++w) {  // 32 values per compare: their bytes' non-zero bits
      const __m256i bytes = _mm256_load_si256(reinterpret_cast<const __m256i*>(seen + 32 * w));
      const uint32_t bits = uint32_t(_mm256_movemask_epi8(_mm256_cmpgt_epi8(bytes, _mm256_setzero_si256())));
      stencils[w >> 1] |= uint64_t(bits) << (32 * (w & 1));
    }
  }
  const uint64_t* miss = kStencilMiss.bits[mask];
  return ((stencils[0] & miss[0]) | (stencils[1] & miss[1]) | (stencils[2] & miss[2]) | (stencils[3] & miss[3])) == 0;
}


void scanSubtile(const uint32_t* const planes[TS_GBUFFER_PLANES], int sx, int sy, int tile_x0,
                 int tile_y0, int frame_width, int frame_height, const CameraRelative& camera,
                 SubtileScan* out) {
  SubtileScan s;
  s.x0 = tile_x0 + sx * int(TS_SUBTILE_W);
  s.y0 = tile_y0 + sy * int(TS_SUBTILE_H);
  s.width = std::clamp(frame_width - s.x0, 0, int(TS_SUBTILE_W));
  s.height = std::clamp(frame_height - s.y0, 0, int(TS_SUBTILE_H));
  s.any_sky = s.width < int(TS_SUBTILE_W) || s.height < int(TS_SUBTILE_H);  // padding is sky
  const size_t base = size_t(sy) * TS_SUBTILE_H * TS_TILE_SIZE + size_t(sx) * TS_SUBTILE_W;
  const uint32_t* z = planes[TS_GBZ] + base;
  const uint32_t* gb1 = planes[TS_GB1] + base;
  const uint32_t* gb2 = planes[TS_GB2] + base;
  // Branch-free per row (the compiler vectorises the reductions): sky pixels contribute the
  // identity of every reduction. While features.def gives every material the id equal to its bit
  // (true today), the bit is a shift of the id; otherwise a 256-entry id -> bit table.
  uint32_t zmin = 0xFFFFFFFFu, zmax = 0, mats = 0, spec = 0, unknown = 0, sky = 0, st_or = 0, st_and = 0xFFu;
  for (int y = 0; y < s.height; ++y) {
    const size_t row = size_t(y) * TS_TILE_SIZE;
    for (int x = 0; x < s.width; ++x) {
      const size_t i = row + size_t(x);
      const uint32_t zw = z[i];
      const uint32_t live = zw < kSkyThreshold ? 0xFFFFFFFFu : 0u;
      sky |= ~live & 1u;
      const uint32_t d = zw >> 8;
      zmin = std::min(zmin, d | ~live);
      zmax = std::max(zmax, d & live);
      const uint32_t id = gb2[i] >> 24;
      const uint32_t known = id < kMaterialIds ? 1u : 0u;
      if constexpr (materialIdsAreBits()) {
        mats |= (1u << (known ? id : 0u)) & live;
      } else {
        mats |= kMaterialBitOfId[id] & live;
      }
      unknown += (1u - known) & live;
      spec |= (((gb1[i] >> 24) != 0u) | (id == TS_MATERIAL_METALLIC)) & live;
      st_or |= zw & 0xFFu & live;
      st_and &= (zw | ~live) & 0xFFu;
    }
  }
  s.any_sky |= sky != 0;
  s.material_bits = mats;
  s.any_specular = spec != 0;
  s.unknown_material_pixels = unknown;
  s.stencil_or = uint8_t(st_or);
  s.stencil_and = uint8_t(st_and);
  s.stencil_plane = z;
  s.any_geometry = zmax >= zmin && zmin != 0xFFFFFFFFu;
  const uint32_t back_lit_bits = (1u << unsigned(Feature::MatSkin)) |
                                 (1u << unsigned(Feature::MatTranslucent)) |
                                 (1u << unsigned(Feature::MatFoliage));  // lit from behind: no normal cone
  s.back_lit = (s.material_bits & back_lit_bits) != 0;
  if (s.any_geometry) {
    s.zmin = zmin;
    s.zmax = zmax;
    s.bounds = regionBounds(camera, frame_width, frame_height, s.x0, s.y0, s.x0 + s.width,
                            s.y0 + s.height, zmin, zmax);
  }
  *out = s;
}

const NormalCone& subtileCone(const uint32_t* const planes[TS_GBUFFER_PLANES], int sx, int sy,
                              SubtileScan* scan) {
  if (!scan->cone_ready) {
    scan->cone_ready = true;
    if (scan->any_geometry && !scan->back_lit) {
      const size_t base = size_t(sy) * TS_SUBTILE_H * TS_TILE_SIZE + size_t(sx) * TS_SUBTILE_W;
      const uint32_t* gb0 = planes[TS_GB0] + base;
      const uint32_t* z = planes[TS_GBZ] + base;
      // The normal bytes' ranges over the live pixels, only for a subtile whose cone is asked for
      // (a separate pass: in the scan's loop its six accumulators spilled the others to the stack).
      uint32_t n_lo[3] = {255, 255, 255}, n_hi[3] = {0, 0, 0};
      for (int y = 0; y < scan->height; ++y)
        for (int x = 0; x < scan->width; ++x) {
          const size_t i = size_t(y) * TS_TILE_SIZE + size_t(x);
          const uint32_t live = z[i] < kSkyThreshold ? 0xFFFFFFFFu : 0u;
          for (int c = 0; c < 3; ++c) {
            const uint32_t b = (gb0[i] >> (8 * c)) & 0xFFu;
            n_lo[c] = std::min(n_lo[c], b | (~live & 0xFFu));
            n_hi[c] = std::max(n_hi[c], b & live);
          }
        }
      bool narrow = true;
      for (int c = 0; c < 3; ++c) narrow &= int(n_hi[c]) - int(n_lo[c]) <= kMaxConeByteRange;
      if (narrow) scan->cone = normalConeFromGB0(gb0, z, int(TS_TILE_SIZE), scan->width, scan->height);
    }
  }
  return scan->cone;
}

}  // namespace tileshade
