// overlay_runtime/subtile_scan.cpp — per-subtile pixel scan (see subtile_scan.h).
#include "overlay_runtime/subtile_scan.h"

#include <algorithm>

#include "master_shader/shading_constants.h"
#include "permutations/permutation_key.h"
#include "scene/gbuffer.h"

namespace tileshade {

// Some pixel has stencil & mask != 0 iff the OR of all stencils does.
bool SubtileScan::stencilAnyMatch(uint8_t mask) const { return (stencil_or & mask) != 0; }

bool SubtileScan::stencilAllMatch(uint8_t mask) const {
  for (int w = 0; w < 4; ++w)
    for (uint64_t bits = stencils[w]; bits; bits &= bits - 1) {
      const int v = w * 64 + __builtin_ctzll(bits);
      if (!(v & mask)) return false;
    }
  return true;
}

static uint32_t materialBit(uint32_t id) {
  switch (id) {
    case TS_MATERIAL_METALLIC: return 1u << unsigned(Feature::MatMetallic);
    case TS_MATERIAL_SKIN: return 1u << unsigned(Feature::MatSkin);
    case TS_MATERIAL_TRANSLUCENT: return 1u << unsigned(Feature::MatTranslucent);
    case TS_MATERIAL_FOLIAGE: return 1u << unsigned(Feature::MatFoliage);
    case TS_MATERIAL_EMISSIVE: return 1u << unsigned(Feature::MatEmissive);
    default: return 1u << unsigned(Feature::MatStandard);
  }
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
  const uint32_t* gb0 = planes[TS_GB0] + base;
  uint32_t zmin = 0xFFFFFFFFu, zmax = 0;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const size_t i = size_t(y) * TS_TILE_SIZE + size_t(x);
      const uint32_t zw = z[i];
      if (zw >= kSkyThreshold) {
        s.any_sky = true;
        continue;
      }
      const uint32_t d = zw >> 8;
      zmin = std::min(zmin, d);
      zmax = std::max(zmax, d);
      const uint32_t id = gb2[i] >> 24;
      s.material_bits |= materialBit(id);
      if (id >= TS_MATERIAL_COUNT) ++s.unknown_material_pixels;
      if ((gb1[i] >> 24) != 0 || id == TS_MATERIAL_METALLIC) s.any_specular = true;
      const uint32_t n = gb0[i];
      for (int c = 0; c < 3; ++c) {
        const uint8_t b = uint8_t(n >> (8 * c));
        s.normal_min[c] = std::min(s.normal_min[c], b);
        s.normal_max[c] = std::max(s.normal_max[c], b);
      }
      const uint32_t st = zw & 0xFFu;
      s.stencils[st >> 6] |= uint64_t(1) << (st & 63);
      s.stencil_or |= uint8_t(st);
    }
  }
  s.any_geometry = zmax >= zmin && zmin != 0xFFFFFFFFu;
  const uint32_t back_lit_bits = (1u << unsigned(Feature::MatSkin)) |
                                 (1u << unsigned(Feature::MatTranslucent)) |
                                 (1u << unsigned(Feature::MatFoliage));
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
    bool narrow = true;
    for (int c = 0; c < 3; ++c) narrow &= int(scan->normal_max[c]) - int(scan->normal_min[c]) <= kMaxConeByteRange;
    if (scan->any_geometry && !scan->back_lit && narrow) {
      const size_t base = size_t(sy) * TS_SUBTILE_H * TS_TILE_SIZE + size_t(sx) * TS_SUBTILE_W;
      scan->cone = normalConeFromGB0(planes[TS_GB0] + base, planes[TS_GBZ] + base, int(TS_TILE_SIZE),
                                     scan->width, scan->height);
    }
  }
  return scan->cone;
}

}  // namespace tileshade
