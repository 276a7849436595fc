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

/* Some lane non-zero / every lane all-ones, as one compare into a mask register (AVX-512) or one
 * vptest (AVX2). (__builtin_reduce_or / _and became a 10-instruction shuffle-and-or tree wherever
 * the result was kept in a variable, e.g. the quad's any_skin ... flags; docs/performance.md
 * section 10.) Exact for any lane values, masks or not. */
TS_INLINE int vany(vi m) {
#if defined(__AVX512F__)
  return __builtin_ia32_cmpd512_mask(m, visplat(0), 4 /* NE */, (unsigned short)0xFFFF) != 0;
#elif defined(__AVX2__)
  typedef long long v4di __attribute__((vector_size(32)));
  typedef int32_t vi8 __attribute__((vector_size(32)));
  const vi8 o = __builtin_shufflevector(m, m, 0, 1, 2, 3, 4, 5, 6, 7) |
                __builtin_shufflevector(m, m, 8, 9, 10, 11, 12, 13, 14, 15);
  return !__builtin_ia32_ptestz256((v4di)o, (v4di)o);
#else
  return __builtin_reduce_or(m) != 0;
#endif
}
TS_INLINE int vall(vi m) {
#if defined(__AVX512F__)
  return __builtin_ia32_cmpd512_mask(m, visplat(-1), 0 /* EQ */, (unsigned short)0xFFFF) == 0xFFFF;
#elif defined(__AVX2__)
  typedef long long v4di __attribute__((vector_size(32)));
  typedef int32_t vi8 __attribute__((vector_size(32)));
  const vi8 a = __builtin_shufflevector(m, m, 0, 1, 2, 3, 4, 5, 6, 7) &
                __builtin_shufflevector(m, m, 8, 9, 10, 11, 12, 13, 14, 15);
  const vi8 ones = {-1, -1, -1, -1, -1, -1, -1, -1};
  return __builtin_ia32_ptestc256((v4di)a, (v4di)ones); /* CF: (~a & ones) == 0 */
#else
  return __builtin_reduce_and(m) == -1;
#endif
}

/* The number of lanes whose sign bit is set (the true lanes of a compare, whose lanes are 0 or -1),
 * counted in a general-purpose register: a mask register (AVX-512) or two movmskps (AVX2), then
 * popcount; every path counts the same lanes for any input. The kernel's lit light-pixel counter,
 * once per light-quad, instead of a vector subtract on the FP pipes (AVX-512). */
TS_INLINE uint32_t vcount(vi m) {
#if defined(__AVX512F__)
  return (uint32_t)__builtin_popcount(__builtin_ia32_cmpd512_mask(m, visplat(0), 1 /* LT */, (unsigned short)0xFFFF));
#elif defined(__AVX2__)
  typedef float vf8 __attribute__((vector_size(32)));
  const vf8 lo = (vf8)__builtin_shufflevector(m, m, 0, 1, 2, 3, 4, 5, 6, 7);
  const vf8 hi = (vf8)__builtin_shufflevector(m, m, 8, 9, 10, 11, 12, 13, 14, 15);
  return (uint32_t)__builtin_popcount((unsigned)__builtin_ia32_movmskps256(lo) |
                                      ((unsigned)__builtin_ia32_movmskps256(hi) << 8));
#else
  return (uint32_t)-__builtin_reduce_add(m >> 31);
#endif
}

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

/* Per-lane table lookup table[idx] (idx in 0..255), exact on every path.
 * AVX-512: no gather. Eight two-source permutes each pick lanes from one 32-entry slice of the
 * table by the index's low 5 bits, and bits 5, 6 and 7 select among the eight results. Measured
 * against one vgatherdps: shading -21% at 1 light per quad, -2% at 1024 lights.
 * AVX2: two gathers fed by the index vector itself. (The plain loop below also became a gather,
 * but LLVM rebuilt its index vector lane by lane from extracted scalars: about 30 instructions per
 * lookup; the explicit gather alone bought shading -13% at 1 light, -5% at 1024.)
 * docs/performance.md section 10. */
TS_INLINE vf vlookup(const float* table, vu idx) {
#if defined(__AVX512F__)
  vf t[16]; /* the copy folds into 16 loads; were it ever a call to memcpy, the blob verifier
             * (build_tools/elf_verifier.cpp: no undefined symbols) would fail the build. Loading
             * through an unaligned may_alias pointer instead measured 5% slower per quad. */
  __builtin_memcpy(t, table, sizeof t);
  const vi i = (vi)idx;
  const vf r0 = __builtin_ia32_vpermi2varps512(t[0], i, t[1]);
  const vf r1 = __builtin_ia32_vpermi2varps512(t[2], i, t[3]);
  const vf r2 = __builtin_ia32_vpermi2varps512(t[4], i, t[5]);
  const vf r3 = __builtin_ia32_vpermi2varps512(t[6], i, t[7]);
  const vf r4 = __builtin_ia32_vpermi2varps512(t[8], i, t[9]);
  const vf r5 = __builtin_ia32_vpermi2varps512(t[10], i, t[11]);
  const vf r6 = __builtin_ia32_vpermi2varps512(t[12], i, t[13]);
  const vf r7 = __builtin_ia32_vpermi2varps512(t[14], i, t[15]);
  const vi b5 = (vi)((idx & vusplat(32u)) != vusplat(0u));
  const vi b6 = (vi)((idx & vusplat(64u)) != vusplat(0u));
  const vi b7 = (vi)((idx & vusplat(128u)) != vusplat(0u));
  const vf lo = vsel(b6, vsel(b5, r3, r2), vsel(b5, r1, r0));
  const vf hi = vsel(b6, vsel(b5, r7, r6), vsel(b5, r5, r4));
  return vsel(b7, hi, lo);
#elif defined(__AVX2__)
  typedef float vf8 __attribute__((vector_size(32)));
  typedef int32_t vi8 __attribute__((vector_size(32)));
  const vi8 all = {-1, -1, -1, -1, -1, -1, -1, -1};
  const vf8 zero = {0, 0, 0, 0, 0, 0, 0, 0};
  const vi8 lo = __builtin_shufflevector((vi)idx, (vi)idx, 0, 1, 2, 3, 4, 5, 6, 7);
  const vi8 hi = __builtin_shufflevector((vi)idx, (vi)idx, 8, 9, 10, 11, 12, 13, 14, 15);
  const vf8 rlo = __builtin_ia32_gatherd_ps256(zero, table, lo, (vf8)all, 4);
  const vf8 rhi = __builtin_ia32_gatherd_ps256(zero, table, hi, (vf8)all, 4);
  return __builtin_shufflevector(rlo, rhi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
#else
  vf r;
  for (int k = 0; k < 16; ++k) r[k] = table[idx[k]];
  return r;
#endif
}

#endif
