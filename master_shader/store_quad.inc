/* master_shader/store_quad.inc — pack a quad to fp16 RGBA and write it to the output (may use PERM_*). */

typedef _Float16 vh32 __attribute__((vector_size(64)));
typedef uint32_t vu16x __attribute__((vector_size(64)));
typedef uint32_t vu32x __attribute__((vector_size(128)));

TS_INLINE void write_rgba_rows(const ts_SubtileJob* job, uint32_t qx, uint32_t qy, vh rh, vh gh,
                               vh bh, vh ah) {
  const vh32 rg = __builtin_shufflevector(rh, gh, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22,
                                          7, 23, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14,
                                          30, 15, 31);
  const vh32 ba = __builtin_shufflevector(bh, ah, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22,
                                          7, 23, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14,
                                          30, 15, 31);
  const vu32x px = __builtin_shufflevector((vu16x)rg, (vu16x)ba, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20,
                                           5, 21, 6, 22, 7, 23, 8, 24, 9, 25, 10, 26, 11, 27, 12,
                                           28, 13, 29, 14, 30, 15, 31);
  uint16_t* out = job->out_rgba + ((qy * 4u) * job->out_stride + qx * 4u) * 4u;
  const uint32_t row_halves = job->out_stride * 4u;
  typedef uint32_t vu8x __attribute__((vector_size(32)));
  const vu8x r0 = __builtin_shufflevector(px, px, 0, 1, 2, 3, 4, 5, 6, 7);
  const vu8x r1 = __builtin_shufflevector(px, px, 8, 9, 10, 11, 12, 13, 14, 15);
  const vu8x r2 = __builtin_shufflevector(px, px, 16, 17, 18, 19, 20, 21, 22, 23);
  const vu8x r3 = __builtin_shufflevector(px, px, 24, 25, 26, 27, 28, 29, 30, 31);
  __builtin_memcpy(out, &r0, 32);
  __builtin_memcpy(out + row_halves, &r1, 32);
  __builtin_memcpy(out + 2 * row_halves, &r2, 32);
  __builtin_memcpy(out + 3 * row_halves, &r3, 32);
}

TS_INLINE void store_quad(const ts_SubtileJob* job, uint32_t qx, uint32_t qy, vf r, vf g, vf b,
                          vi sky) {
  const vf a = vsel(sky, vsplat(0.0f), vsplat(1.0f));
#if PERM_SKY
  r = vsel(sky, vsplat(0.0f), r);
  g = vsel(sky, vsplat(0.0f), g);
  b = vsel(sky, vsplat(0.0f), b);
#endif
  write_rgba_rows(job, qx, qy, ts_pack_half(r), ts_pack_half(g), ts_pack_half(b), ts_pack_half(a));
}

TS_INLINE void store_sky_quad(const ts_SubtileJob* job, uint32_t qx, uint32_t qy) {
  const vh zero = ts_pack_half(vsplat(0.0f));
  write_rgba_rows(job, qx, qy, zero, zero, zero, zero);
}
