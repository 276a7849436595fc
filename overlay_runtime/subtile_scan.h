// overlay_runtime/subtile_scan.h — what a subtile's pixels contain, scanned once per tile from
// the local store: depth extents, materials, specular and sky presence, stencils, normal cone.
#pragma once
#include <cstdint>

#include "overlay_runtime/cull_volume.h"

namespace tileshade {

/// The GB0 bytes that hold the normal (SubtileScan::normal_lo, normal_hi).
constexpr uint32_t kNormalBytes = 0x00FFFFFFu;

struct SubtileScan {
  int x0 = 0, y0 = 0;          ///< frame position of the subtile's top-left pixel
  int width = 0, height = 0;   ///< pixels inside the frame (0 when entirely outside)
  bool any_geometry = false;   ///< some non-sky pixel
  bool any_sky = false;        ///< some sky pixel (including padding outside the frame)
  uint32_t zmin = 0, zmax = 0; ///< depth24 extents of non-sky pixels
  uint32_t material_bits = 0;  ///< presence bits (Feature::Mat*) of the materials found
  bool any_specular = false;   ///< a pixel with specular albedo > 0 or metallic
  bool back_lit = false;       ///< skin, foliage or translucent: lit from behind, no cone culling
  uint32_t unknown_material_pixels = 0;
  mutable uint64_t stencils[4] = {0, 0, 0, 0};  ///< set of stencil values (built on first use)
  mutable bool stencils_ready = false;
  const uint32_t* stencil_plane = nullptr;      ///< the subtile's Z words in the local store
  uint8_t stencil_or = 0;               ///< OR of those values
  uint8_t stencil_and = 0;              ///< AND of those values (0xFF with no live pixel)
  uint32_t normal_lo = kNormalBytes;    ///< bytes 0-2: each GB0 normal byte's min over live pixels
  uint32_t normal_hi = 0;               ///< ... and max (no live pixel: 0xFF and 0, no range)
  NormalCone cone;             ///< valid once cone_ready (computed on first use: cheap subtiles skip it)
  bool cone_ready = false;
  RegionBounds bounds;         ///< valid when any_geometry

  bool stencilAnyMatch(uint8_t mask) const;   ///< some pixel has stencil & mask != 0
  bool stencilAllMatch(uint8_t mask) const;   ///< every pixel has stencil & mask != 0
};

/// Scans subtile (sx, sy) of the tile in `planes` (local-store G-buffer, stride TS_TILE_SIZE). A
/// subtile inside the frame is scanned in vectors (while features.def's material ids are their
/// bits, materialIdsAreBits()), a partial one (or any, with per_pixel: the reference,
/// RenderOptions::vector_scan off) pixel by pixel; both give the same scan.
void scanSubtile(const uint32_t* const planes[TS_GBUFFER_PLANES], int sx, int sy, int tile_x0,
                 int tile_y0, int frame_width, int frame_height, const CameraRelative& camera,
                 SubtileScan* out, bool per_pixel = false);

/// Normal-byte spread above which the cone is not computed: a byte range of 96 is about 45 degrees
/// of one component, so the cone would be too wide to cull anything (skipping it is always safe).
constexpr int kMaxConeByteRange = 96;

/// The subtile's normal cone, computed on first call (never usable for back-lit materials, nor
/// when the live pixels' normal bytes spread more than kMaxConeByteRange in some component): with
/// byte_box, from the scan's byte ranges (normalConeFromByteBox), else from every pixel's normal.
const NormalCone& subtileCone(const uint32_t* const planes[TS_GBUFFER_PLANES], int sx, int sy,
                              SubtileScan* scan, bool byte_box);

}  // namespace tileshade
