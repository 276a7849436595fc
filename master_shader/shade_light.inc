/* master_shader/shade_light.inc — one light on one quad: masks, attenuation, diffuse by material,
 * specular (may use PERM_*). Each term is computed by the same expressions in every permutation;
 * a feature that is off removes only terms that are exactly zero for the subtile, so every
 * permutation produces the übershader's bits. */

typedef struct QuadStats {
  uint64_t tested, att_skipped;
  uint64_t lit;  /* lit (light, pixel) pairs */
  uint64_t spec; /* pairs that evaluated the specular lobe */
  uint64_t lobe_skipped; /* ... whose lobe was exactly 0 at every lane */
} QuadStats;

TS_INLINE vf smoothstep_v(vf e0, vf inv_width, vf x) {
  const vf t = vsaturate((x - e0) * inv_width);
  return t * t * (vsplat(3.0f) - vsplat(2.0f) * t);
}

TS_INLINE void shade_light(const ts_SubtileJob* job, const Surface* s, const ts_Light* L,
                           const int type, vf* acc_r, vf* acc_g, vf* acc_b, QuadStats* st) {
  ++st->tested;
  /* Light vector: to the position, or to the closest point of the segment. */
  vf lvx, lvy, lvz;
  if (PERM_LIGHT_LINE && type == TS_LIGHT_LINE) {
    const vf wx = s->px - vsplat(L->pos[0]), wy = s->py - vsplat(L->pos[1]),
             wz = s->pz - vsplat(L->pos[2]);
    const vf t = vsaturate(vdot3(wx, wy, wz, vsplat(L->axis[0]), vsplat(L->axis[1]), vsplat(L->axis[2])) *
                           vsplat(L->line_inv_len2));
    lvx = vfma(t, vsplat(L->axis[0]), vsplat(L->pos[0])) - s->px;
    lvy = vfma(t, vsplat(L->axis[1]), vsplat(L->pos[1])) - s->py;
    lvz = vfma(t, vsplat(L->axis[2]), vsplat(L->pos[2])) - s->pz;
  } else {
    lvx = vsplat(L->pos[0]) - s->px;
    lvy = vsplat(L->pos[1]) - s->py;
    lvz = vsplat(L->pos[2]) - s->pz;
  }
  const vf d2 = vdot3(lvx, lvy, lvz, lvx, lvy, lvz);
  if (TS_SPECIALISE && (job->options & TS_OPT_ATT_SKIP)) {
    /* Division-free early out: d2 >= cull_dist2 proves att == 0 (kernel_abi.h). */
    vi in_range = d2 < vsplat(L->cull_dist2);
#if PERM_SKY
    in_range &= ~s->sky;
#endif
    if (!vany(in_range)) {
      ++st->att_skipped;
      return;
    }
  }
  vf att = vmax(vsplat(1.0f) / (vsplat((float)TS_ATT_BIAS) + d2) + vsplat(L->threshold), vsplat(0.0f));
#if PERM_SKY
  att = vand(~s->sky, att);
#endif
#if PERM_STENCIL_MASK
  {
    const uint32_t mask = TS_LIGHT_STENCIL(L->flags);
    if (mask) att = vand((vi)((s->stencil & vusplat(mask)) != vusplat(0u)), att);
  }
#endif
#if PERM_CLIP_PLANES
  {
    const uint32_t np = TS_LIGHT_PLANES(L->flags);
    for (uint32_t i = 0; i < np; ++i) {
      const float* pl = job->planes[L->plane_base + i];
      const vf side = vfma(vsplat(pl[0]), s->px, vfma(vsplat(pl[1]), s->py, vfma(vsplat(pl[2]), s->pz, vsplat(pl[3]))));
      att = vand(side >= vsplat(0.0f), att);
    }
  }
#endif
  /* No second early out on !vany(att > 0) here: that branch waits for the division, and one that
   * resolves late costs more than the few pairs it skips (the stencil and plane masks, the band
   * just inside cull_dist2 where att rounds to 0): frame 0.967 without it when the FP pipes are
   * shared, ~1.0 when not (docs/performance.md section 17). Such a pair adds exact zeros (every
   * weight below carries att). */

  /* 1 / |lv|; at the surface point (d2 < TS_MIN_LIGHT_DIST2) L := N. */
  const vf inv_d = ts_rsqrt_nonneg(d2); /* d2 finite, >= 0; d2 ~ 0 selects L = N below */
  const vi at_surface = d2 < vsplat((float)TS_MIN_LIGHT_DIST2);
  /* The unit vector itself only where a term needs it (spot cone, translucency, specular): the
   * diffuse path reads N . L alone (below), and LLVM does not sink these multiplies into the
   * branches by itself. */
#define TS_UNIT_LIGHT_VECTOR()                        \
  const vf lx = vsel(at_surface, s->nx, lvx * inv_d); \
  const vf ly = vsel(at_surface, s->ny, lvy * inv_d); \
  const vf lz = vsel(at_surface, s->nz, lvz * inv_d)
  if (PERM_LIGHT_SPOT && type == TS_LIGHT_SPOT) {
    TS_UNIT_LIGHT_VECTOR();
    const vf cd = -vdot3(vsplat(L->axis[0]), vsplat(L->axis[1]), vsplat(L->axis[2]), lx, ly, lz);
    const vf shape = vsaturate(vfma(cd, vsplat(L->spot_scale), vsplat(L->spot_offset)));
    att = att * (shape * shape);
    /* Outside the cone (or masked by the stencil and planes above) at every lane: skipped. */
    if (TS_SPECIALISE && (job->options & TS_OPT_ATT_SKIP) && !vany(att > vsplat(0.0f))) {
      ++st->att_skipped;
      return;
    }
  }
  st->lit += vcount((vi)(att > vsplat(0.0f)));

  /* Diffuse factor by material (docs/shading.md section 4). */
  /* N . L as (N . lv) / |lv|: the dot product runs beside the square root and the division
   * instead of after them (a shorter dependency chain per light; docs/performance.md section 11).
   * At the surface point L = N, so N . L = N . N there, as before. */
  const vf nl = vsel(at_surface, s->nn, vdot3(s->nx, s->ny, s->nz, lvx, lvy, lvz) * inv_d);
  const vf sat_nl = vsaturate(nl);
  (void)sat_nl; /* unread in keys with neither a diffuse material nor specular (e.g. metallic and
                   skin without specular lights); -Werror would refuse to compile them */
#if PERM_MAT_STANDARD || PERM_MAT_EMISSIVE || PERM_MAT_TRANSLUCENT || PERM_MAT_FOLIAGE
  vf kd = sat_nl; /* standard, emissive, and the base of translucent and foliage */
#else
  vf kd = vsplat(0.0f); /* only metallic and skin pixels: metals have no diffuse, skin is below */
#endif
#if PERM_MAT_METALLIC
  if (s->any_metal) kd = vsel(s->is_metal, vsplat(0.0f), kd);
#endif
#if PERM_MAT_FOLIAGE
  if (s->any_fol) kd = vsel(s->is_fol, vfma(s->m, vsaturate(-nl), sat_nl), kd);
#endif
#if PERM_MAT_TRANSLUCENT
  if (s->any_trans) {
    TS_UNIT_LIGHT_VECTOR();
    const vf vl = vdot3(s->vx, s->vy, s->vz, lx, ly, lz);
    const vf y = vsaturate(-vfma(vsplat((float)TS_TRANSLUCENT_DISTORTION), s->vn, vl));
    const vf y2 = y * y;
    kd = vsel(s->is_trans, vfma(vfma(y2, y2, vsplat((float)TS_TRANSLUCENT_AMBIENT)), s->m, sat_nl), kd);
  }
#endif
  /* The attenuation enters through the weights (the diffuse kd * att here; the skin terms and the
   * specular ks below carry their own * att), so each channel ends in one multiply-add with the
   * light's colour: 7 operations per diffuse light-quad instead of 9 (docs/performance.md
   * section 11). */
  const vf katt = kd * att;
  vf dr = s->ar * katt, dg = s->ag * katt, db = s->ab * katt;
#if PERM_MAT_SKIN
  if (s->any_skin) {
    const vf q = vsaturate((nl + s->skin_w) * s->skin_inv);
    const vf ks = q * s->skin_inv;
    const vf inv_w = vsplat((float)(1.0 / TS_SKIN_SCATTER_WIDTH));
    const vf scatter = smoothstep_v(vsplat(0.0f), inv_w, q) *
                       smoothstep_v(vsplat((float)(2.0 * TS_SKIN_SCATTER_WIDTH)), -inv_w, q);
    dr = vsel(s->is_skin, vfma(s->ar, ks, vsplat((float)TS_SKIN_SCATTER_R) * scatter) * att, dr);
    dg = vsel(s->is_skin, vfma(s->ag, ks, vsplat((float)TS_SKIN_SCATTER_G) * scatter) * att, dg);
    db = vsel(s->is_skin, vfma(s->ab, ks, vsplat((float)TS_SKIN_SCATTER_B) * scatter) * att, db);
  }
#endif

#if PERM_SPECULAR_LIGHTS && PERM_SPECULAR_ALBEDO
  int spec_light = 1;
#if PERM_DIFFUSE_ONLY_LIGHTS
  spec_light = !(L->flags & TS_LIGHT_FLAG_DIFFUSE_ONLY);
#endif
  /* No lane facing the light: every specular term is exactly 0 (it carries saturate(N . L)). */
  if (!TS_SPECIALISE || (spec_light && s->any_spec && vany(nl > vsplat(0.0f)))) {
    ++st->spec;
    TS_UNIT_LIGHT_VECTOR();
    const vf hx = lx + s->vx, hy = ly + s->vy, hz = lz + s->vz;
    const vf h2 = vdot3(hx, hy, hz, hx, hy, hz);
    const vf inv_h = ts_rsqrt_nonneg(h2); /* h2 ~ 0 is masked off by `on` below */
    const vf x = vsaturate(vdot3(s->nx, s->ny, s->nz, hx, hy, hz) * inv_h);
#if TS_SPECIALISE
    /* TS_OPT_LOBE_SKIP: N . H below the lobe cut at every lane (surface.inc) makes the lobe
     * exactly 0 at each, so the terms below would add zeros (+0 to a sum that is not -0) or be
     * masked off by `on`: skipped, the same bits. A glossy surface pays for the lobe only near its
     * highlight (29% of the default frame's specular pairs skipped; docs/performance.md section 18). */
    if ((job->options & TS_OPT_LOBE_SKIP) && !vany(x >= s->lobe_cut))
      ++st->lobe_skipped;
    else
#endif
    {
      const vf c = vsaturate(vdot3(s->vx, s->vy, s->vz, hx, hy, hz) * inv_h);
      const vf om = vsplat(1.0f) - c;
      const vf om2 = om * om;
      const vf om5 = om2 * om2 * om;
#if PERM_SPEC_SG
      const vf lobe = ts_exp2(s->sg_k * (x - vsplat(1.0f)));
#else
      const vf lobe = ts_pow_unit(x, s->spec_power);
#endif
      const vf ks = s->spec_norm * lobe * sat_nl * att;
#if TS_SPECIALISE
      const vi on = s->has_spec & (vi)(h2 >= vsplat((float)TS_MIN_HALF_LEN2));
#else /* TS_STATIC_UBER evaluates diffuse-only lights too: their specular is masked off */
      const vi on = s->has_spec & (vi)(h2 >= vsplat((float)TS_MIN_HALF_LEN2)) & visplat(-(int32_t)spec_light);
#endif
#if PERM_MAT_METALLIC
      if (s->any_metal) {
        dr = dr + vand(on, vfma(vsplat(1.0f) - s->f0r, om5, s->f0r) * ks);
        dg = dg + vand(on, vfma(vsplat(1.0f) - s->f0g, om5, s->f0g) * ks);
        db = db + vand(on, vfma(vsplat(1.0f) - s->f0b, om5, s->f0b) * ks);
      } else
#endif
      {
        /* No metal lane: F0 is grey, so one Fresnel serves all three channels (same bits). */
        const vf spec = vand(on, vfma(vsplat(1.0f) - s->f0r, om5, s->f0r) * ks);
        dr = dr + spec;
        dg = dg + spec;
        db = db + spec;
      }
    }
  }
#endif
  *acc_r = vfma(dr, vsplat(L->color[0]), *acc_r);
  *acc_g = vfma(dg, vsplat(L->color[1]), *acc_g);
  *acc_b = vfma(db, vsplat(L->color[2]), *acc_b);
}
#undef TS_UNIT_LIGHT_VECTOR
