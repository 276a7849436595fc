/* master_shader/kernel_abi.h — THE kernel interface, included by the master shader and the host.
 *
 * Usage (host):
 *     ts_SubtileJob job = {...};            // pointers into the worker's local store
 *     ts_KernelEntry entry = <a permutation's entry point>;
 *     entry(&job);                          // shades one 32x16 subtile (or one light pass of it)
 *
 * Rules:
 *  - Freestanding C11, <stdint.h> only; compiled into position-independent blobs and the host.
 *  - No PERM_* macro may appear here: the layout is identical for every permutation.
 *  - Any change to a struct below changes its recorded size (TS_KERNEL_ABI_STRUCTS) and must bump
 *    TS_KERNEL_ABI_VERSION; blobs record both and the loader refuses a mismatch.
 *  - The kernel reads only what the job points at and writes only out_rgba, accum and counters.
 */
#ifndef TILESHADE_KERNEL_ABI_H
#define TILESHADE_KERNEL_ABI_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TS_KERNEL_ABI_VERSION 3u  /* 2: tile-relative positions (ts_TileOrigin); 3: light_quads_specular, TS_OPT_LOBE_SKIP */

#define TS_TILE_SIZE 64u     /* pixels per tile side */
#define TS_SUBTILE_W 32u     /* subtile width in pixels */
#define TS_SUBTILE_H 16u     /* subtile height in pixels */
#define TS_QUAD_SIZE 4u      /* a quad is 4x4 pixels = 16 SIMD lanes */
#define TS_QUADS_PER_SUBTILE ((TS_SUBTILE_W / TS_QUAD_SIZE) * (TS_SUBTILE_H / TS_QUAD_SIZE))
#define TS_SUBTILE_PIXELS (TS_SUBTILE_W * TS_SUBTILE_H)

/* G-buffer planes of a tile in the local store, in this order. */
enum { TS_GB0 = 0, TS_GB1 = 1, TS_GB2 = 2, TS_GB3 = 3, TS_GBZ = 4, TS_GBUFFER_PLANES = 5 };
/* Light types (master_shader/light_types.def): the subtile loop shades all lights of type 0, then
 * of type 1, ... TS_LIGHT_TYPES is the number of rows. */
enum {
#define TS_LIGHT_TYPE(Name, UPPER, Id, Feature, json, Desc) TS_LIGHT_##UPPER = Id,
#include "master_shader/light_types.def"
  TS_LIGHT_TYPES = 0
#define TS_LIGHT_TYPE(Name, UPPER, Id, Feature, json, Desc) +1
#include "master_shader/light_types.def"
};

/* ts_Light.flags */
#define TS_LIGHT_FLAG_DIFFUSE_ONLY 0x1u
#define TS_LIGHT_STENCIL_SHIFT 8u        /* bits 8-15: stencil mask (0 = unmasked) */
#define TS_LIGHT_PLANES_SHIFT 16u        /* bits 16-18: number of clip planes (0-4) */
#define TS_LIGHT_STENCIL(flags) (((flags) >> TS_LIGHT_STENCIL_SHIFT) & 0xFFu)
#define TS_LIGHT_PLANES(flags) (((flags) >> TS_LIGHT_PLANES_SHIFT) & 0x7u)

/* One light in camera-relative space, prepared by the host (docs/shading.md section 3). */
typedef struct ts_Light {
  float pos[3];         /* point/spot position; line start A */
  float threshold;      /* -1 / (0.01 + R^2) */
  float color[3];       /* radiance C = colour * intensity, clamped */
  uint32_t flags;       /* TS_LIGHT_FLAG_*, stencil mask, clip plane count */
  float axis[3];        /* spot: unit direction D; line: B - A */
  float spot_scale;     /* 1 / max(0.001, cosInner - cosOuter) */
  float spot_offset;    /* -cosOuter * spot_scale */
  float line_inv_len2;  /* 1 / |B - A|^2, or 0 for a degenerate line (a point at A) */
  uint32_t plane_base;  /* index of the first clip plane in ts_SubtileJob.planes */
  float cull_dist2;     /* squared distance at and beyond which att is exactly 0 in float */
} ts_Light;

/* 8-bit -> float lookup tables (the talk's LUT optimisation) for the two decodes that cost a
 * transcendental each: sRGB (a pow 2.4) and specular power (an exp2). Linear decodes (normals,
 * unorm fields) are one multiply-add, cheaper than a 16-lane lookup, and are always computed. */
typedef struct ts_UnpackTables {
  float srgb[256];        /* sRGB-encoded byte -> linear */
  float spec_power[256];  /* smoothness byte -> n = 2^(1 + 10 s) */
} ts_UnpackTables;

/* ts_FrameConstants.options and ts_SubtileJob.options: optimisation switches (all on = default) */
#define TS_OPT_SKIP_SKY_QUADS 0x1u  /* skip all-sky quads */
#define TS_OPT_ATT_SKIP 0x2u        /* skip a light for a quad when no lane is in its range (or spot cone) */
#define TS_OPT_LUT 0x4u             /* 8-bit unpacking by lookup table (else computed) */
#define TS_OPT_DIFFUSE_FAST 0x8u    /* per-quad diffuse-only path when no lane needs specular */
#define TS_OPT_LOBE_SKIP 0x10u      /* skip a light's specular terms for a quad when its lobe is exactly 0 at every lane */
#define TS_OPT_ALL 0x1Fu

/* Camera and frame constants. Position reconstruction (docs/formats.md, "Depth"):
 *   t = ((float)depth24 - depth_origin_hi) - depth_origin_lo
 *   x_ndc = (px + 0.5) * ndc_scale[0] - 1,  y_ndc = 1 - (py + 0.5) * ndc_scale[1]
 *   row_r = cx[r] * x_ndc + cy[r] * y_ndc + cd[r] * t + c0[r]   (r = X, Y, Z, W)
 *   P = (row_X, row_Y, row_Z) / row_W                         (camera-relative world)
 * The depth origin is where row_W vanishes, so row_W keeps full precision near the far plane. */
typedef struct ts_FrameConstants {
  float cx[4], cy[4], cd[4], c0[4];
  float depth_origin_hi, depth_origin_lo;
  float ndc_scale[2];
  float irradiance_scale;
  uint32_t reserved[3];
} ts_FrameConstants;

/* The tile's position origin. The kernel works in positions relative to a point O of the tile
 * (camera-relative world minus O), so a light vector between two nearby points keeps the
 * precision of their distance instead of their distance from the camera (docs/formats.md,
 * "Depth"). With X, Y the pixel centre (x + 0.5, y + 0.5) and D the depth24 (all exact in float):
 *   N_r   = dx[r] * (X - ref_x) + dy[r] * (Y - ref_y) + dd[r] * (D - ref_depth)   (r = X, Y, Z)
 *   P - O = N / row_W   (row_W of ts_FrameConstants),   P = O + (P - O)
 * N vanishes at the reference point, whose position is O. The tile's lights and clip planes are
 * given relative to O. */
typedef struct ts_TileOrigin {
  float origin[3];                 /* O, camera-relative */
  float ref_x, ref_y, ref_depth;   /* the reference point (pixel coordinates, depth24) */
  float dx[3], dy[3], dd[3];
  uint32_t reserved[3];
} ts_TileOrigin;

/* Work counters the kernel adds to (per worker; the host sums them). */
typedef struct ts_KernelCounters {
  uint64_t quads_shaded;
  uint64_t quads_sky_skipped;
  uint64_t light_quads_tested;
  uint64_t light_quads_att_skipped;
  uint64_t lit_light_pixels;   /* (pixel, light) pairs with att > 0 after the masks */
  uint64_t light_quads_specular; /* (light, quad) pairs that evaluated the specular lobe */
  uint64_t light_quads_lobe_skipped; /* ... of those, whose lobe was 0 at every lane (TS_OPT_LOBE_SKIP) */
} ts_KernelCounters;

/* ts_SubtileJob.pass */
#define TS_PASS_FIRST 0x1u  /* initialise with ambient + emission (else continue from accum) */
#define TS_PASS_LAST 0x2u   /* pack to fp16 into out_rgba (else leave the sum in accum) */

/* One subtile (32x16 pixels; outside-frame pixels are padded as sky by the host). */
typedef struct ts_SubtileJob {
  const uint32_t* gbuffer[TS_GBUFFER_PLANES]; /* subtile's first pixel in each tile plane */
  uint32_t row_stride;                        /* words between G-buffer rows */
  uint32_t pixel_x, pixel_y;                  /* frame coordinates of the subtile's top-left */
  uint32_t options;                           /* TS_OPT_* */
  const ts_Light* lights[TS_LIGHT_TYPES];     /* the tile's lights, per type (positions relative to origin) */
  const uint16_t* list[TS_LIGHT_TYPES];       /* this subtile's (or pass's) indices into them */
  uint32_t count[TS_LIGHT_TYPES];
  uint32_t pass;                              /* TS_PASS_* */
  const float (*planes)[4];                   /* clip planes (a, b, c, d), relative to the tile origin */
  const ts_FrameConstants* frame;
  const ts_TileOrigin* origin;                /* positions, lights and planes are relative to it */
  const ts_UnpackTables* tables;
  float* accum;                               /* 3 * TS_SUBTILE_PIXELS floats (multi-pass) */
  uint16_t* out_rgba;                         /* fp16 RGBA of the subtile's first pixel */
  uint32_t out_stride;                        /* pixels between output rows */
  uint32_t reserved;
  ts_KernelCounters* counters;
} ts_SubtileJob;

typedef void (*ts_KernelEntry)(const ts_SubtileJob* job);

/* Every struct of the ABI. A blob header records each one's size separately (blob_format.h), and
 * the loader names the struct whose size differs; kernelAbiLayout() (blob_format.h) is an FNV-1a
 * fingerprint of the same sizes for catalog indexes. Add a struct here when the job points at it. */
#define TS_KERNEL_ABI_STRUCTS(X) \
  X(ts_Light) X(ts_UnpackTables) X(ts_FrameConstants) X(ts_TileOrigin) X(ts_SubtileJob) X(ts_KernelCounters)

#ifdef __cplusplus
}
#endif

#endif /* TILESHADE_KERNEL_ABI_H */
