// overlay_runtime/subtile_scan.cpp — per-subtile pixel scan (see subtile_scan.h).
#include "overlay_runtime/subtile_scan.h"

#include <immintrin.h>

#include <algorithm>
#include <cstring>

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


namespace {
// The reductions of a subtile's pixels, before they become a SubtileScan. Every one is an integer
// OR, AND, min, max or sum, so any order gives the same result: the vector path equals the
// per-pixel one bit for bit (test `scan: the vector and per-pixel scans of a subtile give a
// brute-force pass's facts`). Sky pixels contribute each reduction's identity.
struct ScanSums {
  uint32_t zmin = 0xFFFFFFFFu, zmax = 0, mats = 0, spec = 0, unknown = 0, sky = 0, st_or = 0, st_and = 0xFFu;
  uint32_t normal_lo = kNormalBytes, normal_hi = 0;  // per byte 0-2 of GB0 over live pixels
};

// Width x height pixels from the subtile's top-left words, stride TS_TILE_SIZE. While
// features.def gives every material the id equal to its bit (true today), the bit is a shift of
// the id; otherwise a 256-entry id -> bit table.
ScanSums sumsPerPixel(const uint32_t* z, const uint32_t* gb0, const uint32_t* gb1, const uint32_t* gb2, int width,
                      int height) {
  ScanSums r;
  for (int y = 0; y < height; ++y) {
    const size_t row = size_t(y) * TS_TILE_SIZE;
    for (int x = 0; x < width; ++x) {
      const size_t i = row + size_t(x);
      const uint32_t zw = z[i];
      const uint32_t live = zw < kSkyThreshold ? 0xFFFFFFFFu : 0u;
      r.sky |= ~live & 1u;
      const uint32_t d = zw >> 8;
      r.zmin = std::min(r.zmin, d | ~live);
      r.zmax = std::max(r.zmax, d & live);
      const uint32_t id = gb2[i] >> 24;
      const uint32_t known = id < kMaterialIds ? 1u : 0u;
      if constexpr (materialIdsAreBits()) {
        r.mats |= (1u << (known ? id : 0u)) & live;
      } else {
        r.mats |= kMaterialBitOfId[id] & live;
      }
      r.unknown += (1u - known) & live;
      r.spec |= (((gb1[i] >> 24) != 0u) | (id == TS_MATERIAL_METALLIC)) & live;
      r.st_or |= zw & 0xFFu & live;
      r.st_and &= (zw | ~live) & 0xFFu;
    }
  }
  // The normal bytes' ranges in a pass of their own (in the loop above, their six accumulators
  // spilled the others to the stack).
  uint32_t n_lo[3] = {255, 255, 255}, n_hi[3] = {0, 0, 0};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const size_t i = size_t(y) * TS_TILE_SIZE + size_t(x);
      const uint32_t live = z[i] < kSkyThreshold ? 0xFFFFFFFFu : 0u;
      for (int c = 0; c < 3; ++c) {
        const uint32_t b = (gb0[i] >> (8 * c)) & 0xFFu;
        n_lo[c] = std::min(n_lo[c], b | (~live & 0xFFu));
        n_hi[c] = std::max(n_hi[c], b & live);
      }
    }
  r.normal_lo = n_lo[0] | (n_lo[1] << 8) | (n_lo[2] << 16);
  r.normal_hi = n_hi[0] | (n_hi[1] << 8) | (n_hi[2] << 16);
  return r;
}

// A full subtile (TS_SUBTILE_W x TS_SUBTILE_H) in 8-lane vectors kept across all its rows, reduced
// across lanes once at the end (the per-pixel loop's vectorised form reduced every row: a third
// of its time). Eight accumulators, so they stay in AVX2's 16 registers: the material bits share
// one with the specular flag (bit 31), the unknown-material count one with the sky count (from
// bit 16; both at most 512), and the normal bytes' ranges are byte-wise min and max of whole words.
ScanSums sumsFullSubtile(const uint32_t* z, const uint32_t* gb0, const uint32_t* gb1, const uint32_t* gb2) {
  typedef uint32_t u32x8 __attribute__((vector_size(32)));
  typedef int32_t i32x8 __attribute__((vector_size(32)));
  typedef uint8_t u8x32 __attribute__((vector_size(32)));
  static_assert(TS_SUBTILE_W % 8 == 0, "a subtile row is whole vectors");
  static_assert(kMaterialIds <= 31, "the material bits leave bit 31 to the specular flag");
  static_assert(TS_SUBTILE_PIXELS < (1u << 16), "the unknown-material count fits below bit 16");
  static_assert(kSkyThreshold == 0xFFFFFF00u, "sky is depth word >> 8 == 0xFFFFFF");
  auto load = [](const uint32_t* p) {
    u32x8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  auto splat = [](uint32_t x) { return u32x8{x, x, x, x, x, x, x, x}; };
  const u32x8 sky_depth = splat(0x00FFFFFFu), one = splat(1u), byte = splat(0xFFu), spec_bit = splat(1u << 31),
              sky_unit = splat(1u << 16);
  const i32x8 ids = (i32x8)splat(kMaterialIds), metallic = (i32x8)splat(TS_MATERIAL_METALLIC);
  u32x8 zmin = splat(0xFFFFFFFFu), zmax = {}, flags = {}, counts = {}, st_or = {}, st_and = byte,
        n_lo = splat(kNormalBytes), n_hi = {};
  constexpr uint32_t kRowVectors = TS_SUBTILE_W / 8;
#pragma clang loop unroll(disable)
  for (uint32_t k = 0; k < TS_SUBTILE_H * kRowVectors; ++k) {
    const size_t i = size_t(k / kRowVectors) * TS_TILE_SIZE + size_t(k % kRowVectors) * 8;
    const u32x8 zw = load(z + i), g0 = load(gb0 + i);
    const u32x8 d = zw >> 8;
    const u32x8 dead = (u32x8)(d == sky_depth), live = ~dead;  // zw >= kSkyThreshold
    zmin = __builtin_elementwise_min(zmin, d | dead);
    zmax = __builtin_elementwise_max(zmax, d & live);
    const i32x8 id = (i32x8)(load(gb2 + i) >> 24);  // 0..255: a signed compare is exact
    const u32x8 known = (u32x8)(id < ids);
    const u32x8 spec = (u32x8)(((load(gb1 + i) >> 24) != 0u) | (u32x8)(id == metallic)) & spec_bit;
    flags |= ((one << ((u32x8)id & known)) | spec) & live;
    counts += (one & ~known & live) | (sky_unit & dead);
    st_or |= zw & live;
    st_and &= zw | dead;
    n_lo = (u32x8)__builtin_elementwise_min((u8x32)n_lo, (u8x32)(g0 | dead));
    n_hi = (u32x8)__builtin_elementwise_max((u8x32)n_hi, (u8x32)(g0 & live));
  }
  ScanSums r;
  r.zmin = __builtin_reduce_min(zmin);
  r.zmax = __builtin_reduce_max(zmax);
  const uint32_t f = __builtin_reduce_or(flags), c = __builtin_reduce_add(counts);
  r.mats = f & ~(1u << 31);
  r.spec = f >> 31;
  r.unknown = c & 0xFFFFu;
  r.sky = c >> 16;
  r.st_or = __builtin_reduce_or(st_or) & 0xFFu;
  r.st_and = __builtin_reduce_and(st_and) & 0xFFu;
  const u8x32 lo = (u8x32)n_lo, hi = (u8x32)n_hi;
  r.normal_lo = r.normal_hi = 0;
  for (uint32_t b = 0; b < 3; ++b) {  // byte b of every lane
    uint32_t l = 0xFFu, h = 0;
    for (int j = 0; j < 8; ++j) l = std::min<uint32_t>(l, lo[4 * j + b]), h = std::max<uint32_t>(h, hi[4 * j + b]);
    r.normal_lo |= l << (8 * b);
    r.normal_hi |= h << (8 * b);
  }
  return r;
}
}  // namespace

void scanSubtile(const uint32_t* const planes[TS_GBUFFER_PLANES], int sx, int sy, int tile_x0,
                 int tile_y0, int frame_width, int frame_height, const CameraRelative& camera,
                 SubtileScan* out, bool per_pixel) {
  SubtileScan s;
  s.x0 = tile_x0 + sx * int(TS_SUBTILE_W);
  s.y0 = tile_y0 + sy * int(TS_SUBTILE_H);
  s.width = std::clamp(frame_width - s.x0, 0, int(TS_SUBTILE_W));
  s.height = std::clamp(frame_height - s.y0, 0, int(TS_SUBTILE_H));
  s.any_sky = s.width < int(TS_SUBTILE_W) || s.height < int(TS_SUBTILE_H);  // padding is sky
  const size_t base = size_t(sy) * TS_SUBTILE_H * TS_TILE_SIZE + size_t(sx) * TS_SUBTILE_W;
  const uint32_t* z = planes[TS_GBZ] + base;
  const uint32_t* gb0 = planes[TS_GB0] + base;
  const uint32_t* gb1 = planes[TS_GB1] + base;
  const uint32_t* gb2 = planes[TS_GB2] + base;
  const bool full = !s.any_sky && materialIdsAreBits() && !per_pixel;
  const ScanSums r = full ? sumsFullSubtile(z, gb0, gb1, gb2) : sumsPerPixel(z, gb0, gb1, gb2, s.width, s.height);
  s.any_sky |= r.sky != 0;
  s.material_bits = r.mats;
  s.any_specular = r.spec != 0;
  s.unknown_material_pixels = r.unknown;
  s.stencil_or = uint8_t(r.st_or);
  s.stencil_and = uint8_t(r.st_and);
  s.stencil_plane = z;
  s.normal_lo = r.normal_lo;
  s.normal_hi = r.normal_hi;
  s.any_geometry = r.zmax >= r.zmin && r.zmin != 0xFFFFFFFFu;
  const uint32_t back_lit_bits = (1u << unsigned(Feature::MatSkin)) |
                                 (1u << unsigned(Feature::MatTranslucent)) |
                                 (1u << unsigned(Feature::MatFoliage));  // lit from behind: no normal cone
  s.back_lit = (s.material_bits & back_lit_bits) != 0;
  if (s.any_geometry) {
    s.zmin = r.zmin;
    s.zmax = r.zmax;
    s.bounds = regionBounds(camera, frame_width, frame_height, s.x0, s.y0, s.x0 + s.width,
                            s.y0 + s.height, r.zmin, r.zmax);
  }
  *out = s;
}

const NormalCone& subtileCone(const uint32_t* const planes[TS_GBUFFER_PLANES], int sx, int sy,
                              SubtileScan* scan, bool byte_box) {
  if (!scan->cone_ready) {
    scan->cone_ready = true;
    if (scan->any_geometry && !scan->back_lit) {
      // The normal bytes' ranges over the live pixels come from the scan.
      bool narrow = true;
      for (int c = 0; c < 3; ++c)
        narrow &= int((scan->normal_hi >> (8 * c)) & 0xFFu) - int((scan->normal_lo >> (8 * c)) & 0xFFu) <= kMaxConeByteRange;
      if (narrow && byte_box) {
        scan->cone = normalConeFromByteBox(scan->normal_lo, scan->normal_hi);
      } else if (narrow) {
        const size_t base = size_t(sy) * TS_SUBTILE_H * TS_TILE_SIZE + size_t(sx) * TS_SUBTILE_W;
        scan->cone = normalConeFromGB0(planes[TS_GB0] + base, planes[TS_GBZ] + base, int(TS_TILE_SIZE), scan->width,
                                       scan->height);
      }
    }
  }
  return scan->cone;
}

}  // namespace tileshade
