/* master_shader/surface.inc — unpack one 4x4 quad of the G-buffer into SoA lanes (may use PERM_*). */

typedef struct Surface {
  vf px, py, pz;          /* position relative to the tile origin (ts_TileOrigin) */
  vf vx, vy, vz;          /* unit view vector (towards the eye) */
  vf nx, ny, nz;          /* unit normal */
  vf vn;                  /* V . N */
  vf nn;                  /* N . N (the N . L of a light at the surface point, where L = N) */
  vf ar, ag, ab;          /* linear diffuse albedo */
  vf f0r, f0g, f0b;       /* Fresnel base: albedo for metals, specular albedo otherwise */
  vf m;                   /* material parameter */
  vf spec_power, spec_norm, sg_k;
  vf lobe_cut;            /* N . H below which the lobe is exactly 0 (TS_OPT_LOBE_SKIP; 2 at lanes without specular) */
  vf skin_w, skin_inv;    /* wrap w and 1 / (1 + w) */
  vu stencil;
  vi sky;                 /* lanes that are sky (never lit) */
  vi has_spec;            /* lanes with specular presence */
  vi is_metal, is_skin, is_trans, is_fol, is_em;
  int any_spec, any_skin, any_trans, any_fol, any_em, any_metal;
} Surface;

static const float kLaneCol[16] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3};
static const float kLaneRow[16] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3};

TS_INLINE vf byte_of(vu w, int shift) { return vu2f((w >> shift) & vusplat(0xFFu)); }
TS_INLINE vu byte_idx(vu w, int shift) { return (w >> shift) & vusplat(0xFFu); }

/* sRGB decode computed (the LUT-off path): c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4 */
TS_INLINE vf srgb_decode(vf c) {
  const vf hi = ts_exp2(vsplat(2.4f) * ts_log2((c + vsplat(0.055f)) * vsplat(1.0f / 1.055f)));
  return vsel(c <= vsplat(0.04045f), c * vsplat(1.0f / 12.92f), hi);
}

TS_INLINE void unpack_quad(const ts_SubtileJob* job, uint32_t off, uint32_t qx, uint32_t qy, vu z,
                           vi sky, Surface* s) {
  const uint32_t stride = job->row_stride;
  const ts_FrameConstants* fc = job->frame;
  const ts_UnpackTables* lut = job->tables;
  const int use_lut = (job->options & TS_OPT_LUT) != 0;
  const vu w0 = vload_quad(job->gbuffer[TS_GB0] + off, stride);
  const vu w1 = vload_quad(job->gbuffer[TS_GB1] + off, stride);
  const vu w2 = vload_quad(job->gbuffer[TS_GB2] + off, stride);
  s->sky = sky;
  s->stencil = z & vusplat(0xFFu);

  /* Position: conditioned reconstruction (kernel_abi.h, ts_FrameConstants). */
  vf col, row;
  __builtin_memcpy(&col, kLaneCol, 64);
  __builtin_memcpy(&row, kLaneRow, 64);
  const vf fx = vsplat((float)(job->pixel_x + qx * 4u) + 0.5f) + col;
  const vf fy = vsplat((float)(job->pixel_y + qy * 4u) + 0.5f) + row;
  const vf xn = fx * vsplat(fc->ndc_scale[0]) - vsplat(1.0f);
  const vf yn = vsplat(1.0f) - fy * vsplat(fc->ndc_scale[1]);
  const vf depth = vu2f(z >> 8);
  const vf t = (depth - vsplat(fc->depth_origin_hi)) - vsplat(fc->depth_origin_lo);
  const vf row_w = vfma(vsplat(fc->cx[3]), xn, vfma(vsplat(fc->cy[3]), yn, vfma(vsplat(fc->cd[3]), t, vsplat(fc->c0[3]))));
  const vf inv_w = vsplat(1.0f) / row_w;
  /* Relative to the tile origin: every difference below is exact, so P - O keeps the precision of
   * its own (small) size (kernel_abi.h, ts_TileOrigin). */
  const ts_TileOrigin* o = job->origin;
  const vf ex = fx - vsplat(o->ref_x), ey = fy - vsplat(o->ref_y), ed = depth - vsplat(o->ref_depth);
  s->px = vfma(vsplat(o->dx[0]), ex, vfma(vsplat(o->dy[0]), ey, vsplat(o->dd[0]) * ed)) * inv_w;
  s->py = vfma(vsplat(o->dx[1]), ex, vfma(vsplat(o->dy[1]), ey, vsplat(o->dd[1]) * ed)) * inv_w;
  s->pz = vfma(vsplat(o->dx[2]), ex, vfma(vsplat(o->dy[2]), ey, vsplat(o->dd[2]) * ed)) * inv_w;
  /* The view vector needs the camera-relative position, P = O + (P - O). */
  const vf cpx = s->px + vsplat(o->origin[0]), cpy = s->py + vsplat(o->origin[1]), cpz = s->pz + vsplat(o->origin[2]);
  const vf inv_p = ts_rsqrt(vdot3(cpx, cpy, cpz, cpx, cpy, cpz));
  s->vx = -cpx * inv_p;
  s->vy = -cpy * inv_p;
  s->vz = -cpz * inv_p;

  /* Normal: unorm8 -> [-1, 1], renormalised; an 8-bit normal is never shorter than 0.0068, so
   * the fallback V only guards non-G-buffer data. */
  const vf two_255 = vsplat(2.0f / 255.0f), one = vsplat(1.0f);
  const vf nx = vfma(byte_of(w0, 0), two_255, -one);
  const vf ny = vfma(byte_of(w0, 8), two_255, -one);
  const vf nz = vfma(byte_of(w0, 16), two_255, -one);
  const vf len2 = vdot3(nx, ny, nz, nx, ny, nz);
  const vf inv_n = ts_rsqrt(len2);
  const vi ok = len2 > vsplat(1e-30f);
  s->nx = vsel(ok, nx * inv_n, s->vx);
  s->ny = vsel(ok, ny * inv_n, s->vy);
  s->nz = vsel(ok, nz * inv_n, s->vz);
  s->vn = vdot3(s->vx, s->vy, s->vz, s->nx, s->ny, s->nz);
  s->nn = vdot3(s->nx, s->ny, s->nz, s->nx, s->ny, s->nz);

  /* Albedo, specular albedo, smoothness, material parameter. */
  const vf inv_255 = vsplat(1.0f / 255.0f);
  const vf f0 = byte_of(w1, 24) * inv_255;
  s->m = byte_of(w2, 16) * inv_255;
  if (use_lut) {
    s->ar = vlookup(lut->srgb, byte_idx(w1, 0));
    s->ag = vlookup(lut->srgb, byte_idx(w1, 8));
    s->ab = vlookup(lut->srgb, byte_idx(w1, 16));
    s->spec_power = vlookup(lut->spec_power, byte_idx(w0, 24));
  } else {
    s->ar = srgb_decode(byte_of(w1, 0) * inv_255);
    s->ag = srgb_decode(byte_of(w1, 8) * inv_255);
    s->ab = srgb_decode(byte_of(w1, 16) * inv_255);
    s->spec_power = ts_exp2(vfma(byte_of(w0, 24) * inv_255, vsplat((float)TS_SPEC_POWER_RANGE_LOG2),
                                 vsplat((float)TS_SPEC_POWER_MIN_LOG2)));
  }
  s->spec_norm = vfma(s->spec_power, vsplat((float)(1.0 / TS_SPEC_NORM_DIVISOR)),
                      vsplat((float)(TS_SPEC_NORM_OFFSET / TS_SPEC_NORM_DIVISOR)));
  s->sg_k = (s->spec_power + vsplat((float)TS_SG_OFFSET)) * vsplat((float)TS_INV_LN2);

  const vu id = w2 >> 24;
  const vi live = ~sky;
  s->is_metal = (vi)(id == vusplat(TS_MATERIAL_METALLIC)) & live;
  s->is_skin = (vi)(id == vusplat(TS_MATERIAL_SKIN)) & live;
  s->is_trans = (vi)(id == vusplat(TS_MATERIAL_TRANSLUCENT)) & live;
  s->is_fol = (vi)(id == vusplat(TS_MATERIAL_FOLIAGE)) & live;
  s->is_em = (vi)(id == vusplat(TS_MATERIAL_EMISSIVE)) & live;
  /* TS_STATIC_UBER: every material term on every quad (TS_SPECIALISE, master_shader.c). */
  s->any_skin = PERM_MAT_SKIN && (!TS_SPECIALISE || vany(s->is_skin));
  s->any_trans = PERM_MAT_TRANSLUCENT && (!TS_SPECIALISE || vany(s->is_trans));
  s->any_fol = PERM_MAT_FOLIAGE && (!TS_SPECIALISE || vany(s->is_fol));
  s->any_em = PERM_MAT_EMISSIVE && (!TS_SPECIALISE || vany(s->is_em));
  s->any_metal = PERM_MAT_METALLIC && (!TS_SPECIALISE || vany(s->is_metal));

  s->f0r = s->f0g = s->f0b = f0;
#if PERM_MAT_METALLIC
  s->f0r = vsel(s->is_metal, s->ar, f0);
  s->f0g = vsel(s->is_metal, s->ag, f0);
  s->f0b = vsel(s->is_metal, s->ab, f0);
  s->has_spec = ((vi)(f0 > vsplat(0.0f)) | s->is_metal) & live;
#else
  s->has_spec = (vi)(f0 > vsplat(0.0f)) & live;
#endif
  s->any_spec = !TS_SPECIALISE || vany(s->has_spec) || !(job->options & TS_OPT_DIFFUSE_FAST);
#if TS_SPECIALISE && PERM_SPECULAR_LIGHTS && PERM_SPECULAR_ALBEDO
  /* Once per quad, for the per-light test of shade_light.inc. */
  if (s->any_spec && (job->options & TS_OPT_LOBE_SKIP)) {
#if PERM_SPEC_SG
    const vf cut = ts_sg_zero_below(s->sg_k);
#else
    const vf cut = ts_pow_unit_zero_below(s->spec_power);
#endif
    s->lobe_cut = vsel(s->has_spec, cut, vsplat(2.0f));
  }
#endif

  s->skin_w = s->m * vsplat((float)TS_SKIN_MAX_WRAP);
  s->skin_inv = vsplat(1.0f);
#if PERM_MAT_SKIN
  if (s->any_skin) s->skin_inv = vsplat(1.0f) / (vsplat(1.0f) + s->skin_w);
#endif
}

/* ambient + emission: the per-pixel terms that need no light (docs/shading.md section 2). */
TS_INLINE void initial_radiance(const ts_SubtileJob* job, uint32_t off, const Surface* s, vf* r,
                                vf* g, vf* b) {
  const vu w3 = vload_quad(job->gbuffer[TS_GB3] + off, job->row_stride);
  const vf scale = vsplat(job->frame->irradiance_scale);
  const vf k = vsplat(1.0f / 255.0f) * scale;
  const vf er = byte_of(w3, 0) * k, eg = byte_of(w3, 8) * k, eb = byte_of(w3, 16) * k;
  *r = s->ar * er;
  *g = s->ag * eg;
  *b = s->ab * eb;
#if PERM_MAT_EMISSIVE
  if (s->any_em) {
    const vf em = vand(s->is_em, s->m * vsplat((float)TS_EMISSIVE_SCALE));
    *r = *r + s->ar * em;
    *g = *g + s->ag * em;
    *b = *b + s->ab * em;
  }
#endif
}
