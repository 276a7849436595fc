/* master_shader/kernel_math.h — the kernel's own exp2, log2, reciprocal square root and fp16 pack
 * (no libm in blobs). Accuracy is tested against libm in tests/test_kernel_math.cpp. */
#ifndef TILESHADE_KERNEL_MATH_H
#define TILESHADE_KERNEL_MATH_H

#include "master_shader/simd.h"

#define TS_INF_BITS 0x7F800000

/* Accuracy tiers (compile-time, so the shipping kernel is unchanged when they are off; the
 * host-linked übershader variants of master_shader/CMakeLists.txt set them, `error-report` measures
 * them, `math-accuracy` tabulates them):
 *   TS_MATH_RSQRT_STEPS  0 (shipping): 1/sqrt(x) as a correctly rounded sqrt, then a correctly
 *                        rounded division (both IEEE, so every ISA gives the same bits; the
 *                        divider runs beside the FMA pipes); 3, 2 or 1: a bit-trick estimate and
 *                        that many Newton steps (3 was shipping until docs/performance.md
 *                        section 10);
 *   TS_MATH_FAST_EXP_LOG 1: exp2 and log2 (so pow) by degree-5 polynomials (~1e-5 relative)
 *                        instead of the shipping forms (~1e-7);
 *   TS_MATH_PREV_EXP_LOG 1: the shipping exp2 and log2 until docs/performance.md section 18 (a
 *                        degree-7 Taylor exp2, a degree-9 log2 in m - 1; ~1e-7 as well), kept to
 *                        measure the present ones against. */
#ifndef TS_MATH_RSQRT_STEPS
#define TS_MATH_RSQRT_STEPS 0
#endif
#ifndef TS_MATH_FAST_EXP_LOG
#define TS_MATH_FAST_EXP_LOG 0
#endif
#ifndef TS_MATH_PREV_EXP_LOG
#define TS_MATH_PREV_EXP_LOG 0
#endif

/* 2^xc for xc already in [-126, 127]: round-to-nearest split xc = n + f, |f| <= 0.5, 2^f by a
 * degree-7 Taylor polynomial of e^(f ln 2) (truncation < 5e-9 relative), scaled through the
 * exponent bits. The core of ts_exp2 and ts_pow_unit until docs/performance.md section 18; now
 * the tier TS_MATH_PREV_EXP_LOG. */
TS_INLINE vf ts_exp2_in_range_deg7(vf xc) {
  const vf n = __builtin_elementwise_floor(xc + vsplat(0.5f));
  const vf f = (xc - n) * vsplat(0.69314718055994531f); /* |f| <= ln(2) / 2 */
  vf p = vsplat(1.0f / 5040.0f);
  p = vfma(p, f, vsplat(1.0f / 720.0f));
  p = vfma(p, f, vsplat(1.0f / 120.0f));
  p = vfma(p, f, vsplat(1.0f / 24.0f));
  p = vfma(p, f, vsplat(1.0f / 6.0f));
  p = vfma(p, f, vsplat(0.5f));
  p = vfma(p, f, vsplat(1.0f));
  p = vfma(p, f, vsplat(1.0f));
  return p * (vf)((__builtin_convertvector(n, vi) + visplat(127)) << 23);
}

/* Shipping since docs/performance.md section 18: the same split, 2^f by a degree-6 near-minimax
 * polynomial in f itself (mpmath.chebyfit of 2^f on [-0.5, 0.5]: absolute error 1.95e-9, below
 * the degree-7 Taylor form's 5e-9, with no multiply by ln 2 and one term fewer: two operations
 * fewer per exp2). ts_exp2_in_range_deg7 stays as the tier TS_MATH_PREV_EXP_LOG. */
TS_INLINE vf ts_exp2_in_range_minimax6(vf xc) {
  const vf n = __builtin_elementwise_floor(xc + vsplat(0.5f));
  const vf f = xc - n; /* [-0.5, 0.5], exact */
  vf p = vsplat(0.00015461444698569129f);
  p = vfma(p, f, vsplat(0.0013400428177615838f));
  p = vfma(p, f, vsplat(0.0096180566785246381f));
  p = vfma(p, f, vsplat(0.055503272266703021f));
  p = vfma(p, f, vsplat(0.24022650922288758f));
  p = vfma(p, f, vsplat(0.6931472067028326f));
  p = vfma(p, f, vsplat(1.0f));
  return p * (vf)((__builtin_convertvector(n, vi) + visplat(127)) << 23);
}

/* The fast tier of ts_exp2_in_range_deg7: the Taylor polynomial to degree 5 (truncation
 * f^6 / 720 < 2.5e-6 relative). */
TS_INLINE vf ts_exp2_in_range_deg5(vf xc) {
  const vf n = __builtin_elementwise_floor(xc + vsplat(0.5f));
  const vf f = (xc - n) * vsplat(0.69314718055994531f);
  vf p = vsplat(1.0f / 120.0f);
  p = vfma(p, f, vsplat(1.0f / 24.0f));
  p = vfma(p, f, vsplat(1.0f / 6.0f));
  p = vfma(p, f, vsplat(0.5f));
  p = vfma(p, f, vsplat(1.0f));
  p = vfma(p, f, vsplat(1.0f));
  return p * (vf)((__builtin_convertvector(n, vi) + visplat(127)) << 23);
}

#if TS_MATH_FAST_EXP_LOG
#define ts_exp2_in_range ts_exp2_in_range_deg5
#elif TS_MATH_PREV_EXP_LOG
#define ts_exp2_in_range ts_exp2_in_range_deg7
#else
#define ts_exp2_in_range ts_exp2_in_range_minimax6
#endif

/* 2^x. x < -126 -> 0 (a denormal result would be flushed anyway), x > 127.5 -> +Inf, NaN -> NaN. */
TS_INLINE vf ts_exp2(vf x) {
  vf r = ts_exp2_in_range(vmin(vmax(x, vsplat(-126.0f)), vsplat(127.0f)));
  r = vsel(x < vsplat(-126.0f), vsplat(0.0f), r);
  r = vsel(x > vsplat(127.5f), (vf)visplat(TS_INF_BITS), r);
  return vsel(x != x, x, r);
}

/* The mantissa split of ts_log2_normal: x = 2^e m, u = m - 1 in [sqrt(1/2) - 1, sqrt(2) - 1). */
TS_INLINE vf ts_log2_split(vf x, vf* e_out) {
  const vi bits = (vi)x;
  vi e = ((bits >> 23) & visplat(0xFF)) - visplat(127);
  vi mb = (bits & visplat(0x007FFFFF)) | visplat(0x3F800000); /* m in [1, 2) */
  const vi big = (vf)mb > vsplat(1.41421356f);
  mb = (vi)vsel(big, (vf)(mb - visplat(0x00800000)), (vf)mb); /* m /= 2 */
  e = e + (big & visplat(1));
  *e_out = __builtin_convertvector(e, vf);
  return (vf)mb - vsplat(1.0f);
}

/* log2 of a finite, normal x > 0: x = 2^e * m with m in [sqrt(1/2), sqrt(2)); ln m = u P(u),
 * u = m - 1 (exact), P a degree-9 Chebyshev fit of ln(1 + u) / u on that interval (relative error
 * ~1e-7 in float, and no division; relative accuracy holds near x = 1, where pow(x, 2048) is
 * most sensitive). The core of ts_log2 and ts_pow_unit until docs/performance.md section 18; now
 * the tier TS_MATH_PREV_EXP_LOG. */
TS_INLINE vf ts_log2_normal_deg9(vf x) {
  vf e;
  const vf u = ts_log2_split(x, &e);
  vf p = vsplat(-0.07451186226757509f);
  p = vfma(p, u, vsplat(0.12806610435006951f));
  p = vfma(p, u, vsplat(-0.13266031360917081f));
  p = vfma(p, u, vsplat(0.14199650097916023f));
  p = vfma(p, u, vsplat(-0.16608369414088408f));
  p = vfma(p, u, vsplat(0.20000939440373094f));
  p = vfma(p, u, vsplat(-0.2500157909915946f));
  p = vfma(p, u, vsplat(0.33333345349807466f));
  p = vfma(p, u, vsplat(-0.49999988496142867f));
  p = vfma(p, u, vsplat(0.99999999938325496f));
  return vfma(u * p, vsplat(1.44269504088896341f), e);
}

/* Shipping since docs/performance.md section 18: ln m = 2 atanh(s) with s = (m - 1) / (m + 1) in
 * [-0.1716, 0.1716] (an IEEE division, on the divider beside the FMA pipes), and
 * 2 atanh(s) / (s ln 2) a degree-3 near-minimax polynomial in z = s^2 (mpmath.chebyfit on
 * [0, 0.02944]: relative error 7e-10 before rounding). Six FMA-pipe operations (an add, a
 * multiply, four multiply-adds) against ts_log2_normal_deg9's eleven, which stays as the tier
 * TS_MATH_PREV_EXP_LOG. m - 1 is exact; m + 1 is computed as u + 2 (one rounding, as m + 1 would
 * be); x = 1 gives exactly 0. */
TS_INLINE vf ts_log2_normal_atanh(vf x) {
  vf e;
  const vf u = ts_log2_split(x, &e);
  const vf s = u / (u + vsplat(2.0f));
  const vf z = s * s;
  vf p = vsplat(0.43171769745887384f);
  p = vfma(p, z, vsplat(0.57671518601902343f));
  p = vfma(p, z, vsplat(0.96179883880211f));
  p = vfma(p, z, vsplat(2.8853900798033363f));
  return vfma(s, p, e);
}

/* The fast tier of ts_log2_normal_deg9: a degree-5 fit of ln(1 + u) / u at the Chebyshev nodes of
 * the same interval (relative error 8.4e-6). */
TS_INLINE vf ts_log2_normal_deg5(vf x) {
  vf e;
  const vf u = ts_log2_split(x, &e);
  vf p = vsplat(-0.14021623281128265f);
  p = vfma(p, u, vsplat(0.2196570849519359f));
  p = vfma(p, u, vsplat(-0.2543335636139886f));
  p = vfma(p, u, vsplat(0.3326590581299036f));
  p = vfma(p, u, vsplat(-0.49989480240361933f));
  p = vfma(p, u, vsplat(1.0000037423879464f));
  return vfma(u * p, vsplat(1.44269504088896341f), e);
}

#if TS_MATH_FAST_EXP_LOG
#define ts_log2_normal ts_log2_normal_deg5
#elif TS_MATH_PREV_EXP_LOG
#define ts_log2_normal ts_log2_normal_deg9
#else
#define ts_log2_normal ts_log2_normal_atanh
#endif

/* log2(x). x = 0 -> -Inf, x < 0 or NaN -> NaN, +Inf -> +Inf. Denormal inputs read as 0 (DAZ). */
TS_INLINE vf ts_log2(vf x) {
  vf r = ts_log2_normal(x);
  const vi exp_field = ((vi)x >> 23) & visplat(0xFF);
  r = vsel((exp_field == visplat(0)) | (vi)(x == vsplat(0.0f)), (vf)visplat((int32_t)0xFF800000), r);
  r = vsel(x == (vf)visplat(TS_INF_BITS), x, r);
  r = vsel((x < vsplat(0.0f)) | (x != x), (vf)visplat(0x7FC00000), r);
  return r;
}

/* x^y for x in [0, 1] and y >= 0 (the specular lobe (N.H)^n) as exp2(y log2 x). On that domain
 * the argument of exp2 is in [-Inf, 0] and log2's argument is finite and non-negative, so the
 * NaN/Inf/overflow handling of the general functions is not needed; x = 0 -> 0, x = 1 -> 1.
 * Defined once over the cores of each math tier: ts_pow_unit is this build's (the kernels'), the
 * _fast and _prev forms are the tiers' own, for `math-accuracy` and the tests to compare. */
#define TS_DEFINE_POW_UNIT(name, log2_normal, exp2_in_range)                       \
  TS_INLINE vf name(vf x, vf y) {                                                  \
    const vf t = y * log2_normal(x);                                               \
    const vf r = exp2_in_range(vmax(t, vsplat(-126.0f)));                          \
    return vsel((t < vsplat(-126.0f)) | (vi)(x == vsplat(0.0f)), vsplat(0.0f), r); \
  }
TS_DEFINE_POW_UNIT(ts_pow_unit, ts_log2_normal, ts_exp2_in_range)
TS_DEFINE_POW_UNIT(ts_pow_unit_fast, ts_log2_normal_deg5, ts_exp2_in_range_deg5)  /* TS_MATH_FAST_EXP_LOG */
TS_DEFINE_POW_UNIT(ts_pow_unit_prev, ts_log2_normal_deg9, ts_exp2_in_range_deg7)  /* TS_MATH_PREV_EXP_LOG */
#undef TS_DEFINE_POW_UNIT

/* The lobe cut of ts_pow_unit(., y): every x below it (x >= 0) gives exactly 0, because the
 * exponent t = y log2 x is then below -127 + (rounding), past the -126 where ts_pow_unit returns 0
 * (TS_LOBE_CUT_T = 127 leaves a margin of 1 in t against the polynomials' ~1e-7 and the
 * roundings; tests/test_kernel_math.cpp checks the floats below every smoothness byte's cut). */
#define TS_LOBE_CUT_T 127.0f
TS_INLINE vf ts_pow_unit_zero_below(vf y) { return ts_exp2(vsplat(-TS_LOBE_CUT_T) / y); }

/* The same for the spherical-Gaussian lobe ts_exp2(k (x - 1)): 1 - T / k (below 0 for small k:
 * no x then). */
TS_INLINE vf ts_sg_zero_below(vf k) { return vsplat(1.0f) - vsplat(TS_LOBE_CUT_T) / k; }

/* 1/sqrt(x) for finite x >= 0: bit-trick estimate refined by `steps` Newton steps
 * y' = y (1.5 - 0.5 x y^2) (3 steps: relative error ~1e-7), without special-value guards. x = 0
 * gives a large finite value, so callers that select a fallback for tiny x (the light at the
 * surface point, L = -V) never see a NaN. `steps` is a constant: the loop unrolls. */
TS_INLINE vf ts_rsqrt_nonneg_steps(vf x, const int steps) {
  const vf half_x = vsplat(0.5f) * x;
  vf y = (vf)(visplat(0x5F375A86) - ((vi)x >> 1));
  for (int i = 0; i < steps; ++i) y = y * vfma(-half_x * y, y, vsplat(1.5f));
  return y;
}

/* The kernel's 1/sqrt(x) for finite x >= 0, without special-value guards. Shipping
 * (TS_MATH_RSQRT_STEPS 0): sqrt then divide, both correctly rounded (two roundings: 1.49 ULP at
 * most over every float of [1, 4), `math-accuracy`); x = 0 gives +Inf, and callers select a fallback for tiny x (the light at the
 * surface point) or mask the lane (a zero half vector), so its NaN products never reach a sum.
 * 1-3: that many Newton steps on the estimate (the error-report's math tiers). */
TS_INLINE vf ts_rsqrt_nonneg(vf x) {
#if TS_MATH_RSQRT_STEPS == 0
  return vsplat(1.0f) / __builtin_elementwise_sqrt(x);
#else
  return ts_rsqrt_nonneg_steps(x, TS_MATH_RSQRT_STEPS);
#endif
}

/* 1/sqrt(x) with guards: x = 0 (or denormal) -> +Inf, x = +Inf -> 0, x < 0 / NaN -> NaN.
 * (The Newton tiers need the guards: a raw rsqrt(0) = Inf makes the step produce NaN, rsqrt(Inf) = 0 likewise.) */
TS_INLINE vf ts_rsqrt(vf x) {
  vf y = ts_rsqrt_nonneg(x);
  const vi tiny = ((vi)x & visplat(0x7F800000)) == visplat(0);
  y = vsel(tiny, (vf)visplat(TS_INF_BITS), y);
  y = vsel(x == (vf)visplat(TS_INF_BITS), vsplat(0.0f), y);
  return vsel((x < vsplat(0.0f)) | (x != x), (vf)visplat(0x7FC00000), y);
}

/* The HDR store rule (SHADING_REFERENCE 4.2): max(x, 0) first (NaN -> 0), then min(x, 65504),
 * then round-to-nearest-even to binary16 (vcvtps2ph). Never produces NaN or Inf. */
TS_INLINE vh ts_pack_half(vf x) {
  const vf c = vmin(vmax(x, vsplat(0.0f)), vsplat(65504.0f));
  return __builtin_convertvector(c, vh);
}

#endif
