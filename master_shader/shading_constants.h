/* master_shader/shading_constants.h — the shading model's constants, shared by the kernel and the
 * double-precision reference (docs/shading.md). Plain C, no PERM_* macros, no dependencies. */
#ifndef TILESHADE_SHADING_CONSTANTS_H
#define TILESHADE_SHADING_CONSTANTS_H

/* Point attenuation: att = max(0, 1/(TS_ATT_BIAS + d^2) + threshold). */
#define TS_ATT_BIAS 0.01
/* Spot falloff guard: scale = 1 / max(TS_SPOT_MIN_COS_DELTA, cos(inner) - cos(outer)). */
#define TS_SPOT_MIN_COS_DELTA 0.001
/* Line lights shorter than this (squared length) are point lights at their start. */
#define TS_LINE_MIN_LENGTH2 1.0e-12
/* Below this squared length a light vector is "at the surface": L := N. */
#define TS_MIN_LIGHT_DIST2 1.0e-20
/* Below this squared length of L + V the half vector is undefined: specular := 0. */
#define TS_MIN_HALF_LEN2 1.0e-12
/* Robust normalise: below this squared length the vector is rescaled first (then a fallback). */
#define TS_MIN_NORMAL_LEN2 1.0e-30
/* Light colour * intensity is clamped per channel to this finite maximum at setup. */
#define TS_MAX_LIGHT_RADIANCE 1.0e8

/* Specular power n = 2^(1 + 10 s); Sloan-Hoffman normalisation (n + 8) / 8 (pi folded in). */
#define TS_SPEC_POWER_MIN_LOG2 1.0
#define TS_SPEC_POWER_RANGE_LOG2 10.0
#define TS_SPEC_NORM_OFFSET 8.0
#define TS_SPEC_NORM_DIVISOR 8.0
/* Spherical-Gaussian mode: pow(x, n) ~ exp2(k (x - 1)), k = (n + TS_SG_OFFSET) / ln 2. */
#define TS_SG_OFFSET 1.0
#define TS_INV_LN2 1.4426950408889634

/* Skin: energy-conserving wrap w = material parameter * TS_SKIN_MAX_WRAP, plus a scatter tint. */
#define TS_SKIN_MAX_WRAP 1.0
#define TS_SKIN_SCATTER_WIDTH 0.3
#define TS_SKIN_SCATTER_R 0.15
#define TS_SKIN_SCATTER_G 0.03
#define TS_SKIN_SCATTER_B 0.02
/* Translucent (Barre-Brisebois): LT = L + N * distortion; (saturate(V . -LT))^4 + ambient. */
#define TS_TRANSLUCENT_DISTORTION 0.2
#define TS_TRANSLUCENT_AMBIENT 0.05
/* Emissive: emission = albedo * material parameter * TS_EMISSIVE_SCALE. */
#define TS_EMISSIVE_SCALE 16.0

/* G-buffer material ids (GB2 byte 3). Any other id shades as standard and is counted. */
#define TS_MATERIAL_STANDARD 0
#define TS_MATERIAL_METALLIC 1
#define TS_MATERIAL_SKIN 2
#define TS_MATERIAL_TRANSLUCENT 3
#define TS_MATERIAL_FOLIAGE 4
#define TS_MATERIAL_EMISSIVE 5
#define TS_MATERIAL_COUNT 6

#endif
