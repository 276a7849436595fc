/* master_shader/simd.h — 16-lane SIMD types and helpers on clang vector extensions (one 4x4 quad
 * per register: a zmm on AVX-512, two ymm on AVX2). Freestanding; C and C++; no PERM_* macros. */
#ifndef TILESHADE_SIMD_H
#define TILESHADE_SIMD_H

#include <stdint.h>

typedef float vf __attribute__((vector_size(64)));     /* 16 x float */
typedef int32_t vi __attribute__((vector_size(64)));   /* 16 x int32 (masks: 0 or -1) */
typedef uint32_t vu __attribute__((vector_size(64)));  /* 16 x uint32 */
typedef uint32_t vu4 __attribute__((vector_size(16)));
typedef float vf4 __attribute__((vector_size(16)));
typedef _Float16 vh __attribute__((vector_size(32)));  /* 16 x binary16 */

#define TS_INLINE static inline __attribute__((always_inline))

TS_INLINE vf vsplat(float x) { return (vf){x, x, x, x, x, x, x, x, x, x, x, x, x, x, x, x}; }
TS_INLINE vi visplat(int32_t x) { return (vi){x, x, x, x, x, x, x, x, x, x, x, x, x, x, x, x}; }
TS_INLINE vu vusplat(uint32_t x) { return (vu){x, x, x, x, x, x, x, x, x, x, x, x, x, x, x, x}; }

/* Bitwise select: lanes where m is all-ones take a, others b. Exact (no arithmetic). */
TS_INLINE vf vsel(vi m, vf a, vf b) { return (vf)(((vi)a & m) | ((vi)b & ~m)); }
TS_INLINE vf vand(vi m, vf a) { return (vf)((vi)a & m); } /* a where m, else +0 */

/* min/max return the non-NaN operand (so vmax(NaN, 0) = 0). */
TS_INLINE vf vmax(vf a, vf b) { return __builtin_elementwise_max(a, b); }
TS_INLINE vf vmin(vf a, vf b) { return __builtin_elementwise_min(a, b); }
TS_INLINE vf vsaturate(vf x) { return vmin(vmax(x, vsplat(0.0f)), vsplat(1.0f)); }
/* a * b + c with one rounding (vfmadd on AVX2 and AVX-512 alike, so both ISAs agree bit for bit). */
TS_INLINE vf vfma(vf a, vf b, vf c) { return __builtin_elementwise_fma(a, b, c); }
/* Dot products, fused in a fixed order. */
TS_INLINE vf vdot3(vf ax, vf ay, vf az, vf bx, vf by, vf bz) { return vfma(ax, bx, vfma(ay, by, az * bz)); }

TS_INLINE int vany(vi m) { return __builtin_reduce_or(m) != 0; }
TS_INLINE int vall(vi m) { return __builtin_reduce_and(m) == -1; }

TS_INLINE vf vu2f(vu x) { return __builtin_convertvector((vi)x, vf); } /* x < 2^31 */

/* Loads a 4x4 block of 32-bit words (rows `stride` words apart) into lanes 4*row + col. */
TS_INLINE vu vload_quad(const uint32_t* p, uint32_t stride) {
  vu4 r0, r1, r2, r3;
  __builtin_memcpy(&r0, p, 16);
  __builtin_memcpy(&r1, p + stride, 16);
  __builtin_memcpy(&r2, p + 2 * stride, 16);
  __builtin_memcpy(&r3, p + 3 * stride, 16);
  typedef uint32_t vu8 __attribute__((vector_size(32)));
  vu8 lo = __builtin_shufflevector(r0, r1, 0, 1, 2, 3, 4, 5, 6, 7);
  vu8 hi = __builtin_shufflevector(r2, r3, 0, 1, 2, 3, 4, 5, 6, 7);
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}

TS_INLINE vf vload_quad_f(const float* p, uint32_t stride) {
  return (vf)vload_quad((const uint32_t*)(const void*)p, stride);
}

TS_INLINE void vstore_quad_f(float* p, uint32_t stride, vf v) {
  vf4 r0 = __builtin_shufflevector(v, v, 0, 1, 2, 3);
  vf4 r1 = __builtin_shufflevector(v, v, 4, 5, 6, 7);
  vf4 r2 = __builtin_shufflevector(v, v, 8, 9, 10, 11);
  vf4 r3 = __builtin_shufflevector(v, v, 12, 13, 14, 15);
  __builtin_memcpy(p, &r0, 16);
  __builtin_memcpy(p + stride, &r1, 16);
  __builtin_memcpy(p + 2 * stride, &r2, 16);
  __builtin_memcpy(p + 3 * stride, &r3, 16);
}

/* Per-lane table lookup table[idx] (idx in 0..255). */
TS_INLINE vf vlookup(const float* table, vu idx) {
  vf r;
  for (int i = 0; i < 16; ++i) r[i] = table[idx[i]];
  return r;
}

#endif
