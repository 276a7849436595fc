/* master_shader/master_shader.c — the megashader: one freestanding C source whose features are
 * switched by PERM_* defines (always defined to 0 or 1; -Wundef -Werror). Compiled once per key
 * into position-independent blobs, and with every presence feature on into the übershader.
 *
 * Per subtile (32x16 pixels = 32 quads of 4x4): unpack the quad's G-buffer to 16 SoA lanes, add
 * the point lights, then the spot lights, then the line lights of the subtile's lists, and pack
 * to fp16 RGBA (docs/shading.md is the definition; kernel_abi.h the interface). No libc, no libm,
 * no writable globals, no static constructors. */
#include "master_shader/kernel_abi.h"
#include "master_shader/kernel_math.h"
#include "master_shader/shading_constants.h"

#ifndef TS_KERNEL_ENTRY
#define TS_KERNEL_ENTRY ts_shade_subtile
#endif

/* TS_STATIC_UBER (defined only for the bench's static übershader, never for a permutation or the
 * shipping übershader): no runtime specialisation at all. Every feature is evaluated on every quad
 * and every light, branch-free, and its result selected by masks (a GPU megashader's form): no
 * sky-quad skip, no attenuation early-out, no per-quad material or specular branches. */
#ifdef TS_STATIC_UBER
#define TS_SPECIALISE 0
#else
#define TS_SPECIALISE 1
#endif

#include "master_shader/surface.inc"
#include "master_shader/shade_light.inc"
#include "master_shader/store_quad.inc"

/* The light types this kernel shades, as a bit mask over their ids (light_types.def). A new type
 * adds its PERM_ bit here and its count to the assertion (which fails on a new row of the table
 * until then; docs/extending.md). */
_Static_assert(TS_LIGHT_TYPES == 3, "add the new light type's PERM_LIGHT_ bit to kShadedLightTypes");
static const uint32_t kShadedLightTypes = ((uint32_t)PERM_LIGHT_POINT << TS_LIGHT_POINT) |
                                          ((uint32_t)PERM_LIGHT_SPOT << TS_LIGHT_SPOT) |
                                          ((uint32_t)PERM_LIGHT_LINE << TS_LIGHT_LINE);

__attribute__((visibility("default"))) void TS_KERNEL_ENTRY(const ts_SubtileJob* job) {
  const uint32_t stride = job->row_stride;
  uint64_t quads_shaded = 0, quads_sky = 0;
  QuadStats st = {0, 0, 0, 0, 0};
  for (uint32_t q = 0; q < TS_QUADS_PER_SUBTILE; ++q) {
    const uint32_t qx = q & 7u, qy = q >> 3;
    const uint32_t off = qy * 4u * stride + qx * 4u;
    const uint32_t acc_off = qy * 4u * TS_SUBTILE_W + qx * 4u;
    const vu z = vload_quad(job->gbuffer[TS_GBZ] + off, stride);
#if PERM_SKY
    const vi sky = (vi)(z >= vusplat(0xFFFFFF00u));
    if (TS_SPECIALISE && (job->options & TS_OPT_SKIP_SKY_QUADS) && vall(sky)) {
      if (job->pass & TS_PASS_LAST) store_sky_quad(job, qx, qy);
      ++quads_sky;
      continue;
    }
#else
    const vi sky = visplat(0);
#endif
    Surface s;
    unpack_quad(job, off, qx, qy, z, sky, &s);
    vf r, g, b;
    if (job->pass & TS_PASS_FIRST) {
      initial_radiance(job, off, &s, &r, &g, &b);
    } else {
      r = vload_quad_f(job->accum + acc_off, TS_SUBTILE_W);
      g = vload_quad_f(job->accum + TS_SUBTILE_PIXELS + acc_off, TS_SUBTILE_W);
      b = vload_quad_f(job->accum + 2 * TS_SUBTILE_PIXELS + acc_off, TS_SUBTILE_W);
    }
    /* One light loop for every type, the type a run-time value: shade_light is inlined once rather
     * than once per type (each type's terms are behind `type ==` branches that a run of lights of
     * one type predicts): a sixth to a fifth less compile CPU per build, about 1% more shading
     * (docs/performance.md section 14). Types in id order, lights in list order, as before. */
#pragma clang loop unroll(disable)
    for (int type = 0; type < TS_LIGHT_TYPES; ++type) {
      if (!((kShadedLightTypes >> type) & 1u)) continue;
      const ts_Light* lights = job->lights[type];
      const uint16_t* list = job->list[type];
      const uint32_t n = job->count[type];
      for (uint32_t i = 0; i < n; ++i) shade_light(job, &s, &lights[list[i]], type, &r, &g, &b, &st);
    }
    if (job->pass & TS_PASS_LAST) {
      store_quad(job, qx, qy, r, g, b, sky);
    } else {
      vstore_quad_f(job->accum + acc_off, TS_SUBTILE_W, r);
      vstore_quad_f(job->accum + TS_SUBTILE_PIXELS + acc_off, TS_SUBTILE_W, g);
      vstore_quad_f(job->accum + 2 * TS_SUBTILE_PIXELS + acc_off, TS_SUBTILE_W, b);
    }
    ++quads_shaded;
  }
  ts_KernelCounters* c = job->counters;
  c->quads_shaded += quads_shaded;
  c->quads_sky_skipped += quads_sky;
  c->light_quads_tested += st.tested;
  c->light_quads_att_skipped += st.att_skipped;
  c->lit_light_pixels += st.lit;
  c->light_quads_specular += st.spec;
  c->light_quads_lobe_skipped += st.lobe_skipped;
}
