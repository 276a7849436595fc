// reference/reference_brdf.h — the double-precision BRDF pieces of docs/shading.md used by the reference.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

#include "master_shader/shading_constants.h"
#include "reference/reference_shader.h"
#include "scene/hdr_image.h"

// Everything here is inline so the reference shader and the tests evaluate the very same formula
// (the furnace and SG tests integrate these functions, not copies of them).
namespace tileshade::ref {

inline double saturate(double x) { return std::fmin(std::fmax(x, 0.0), 1.0); }

/// smoothstep(e0, e1, x) = t^2 (3 - 2t), t = saturate((x - e0) / (e1 - e0)); e0 != e1 required.
inline double smoothstep(double e0, double e1, double x) {
  const double t = saturate((x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}

/// Robust normalise (docs/shading.md §1): rescale tiny or huge vectors first, else the fallback.
inline glm::dvec3 robustNormalize(glm::dvec3 v, const glm::dvec3& fallback) {
  double len2 = glm::dot(v, v);
  if (!(len2 > TS_MIN_NORMAL_LEN2) || !std::isfinite(len2)) {
    const double m = std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
    if (!(m > 0.0) || !std::isfinite(m)) return fallback;
    v /= m;
    len2 = glm::dot(v, v);
    if (!(len2 > 0.0) || !std::isfinite(len2)) return fallback;
  }
  return v / std::sqrt(len2);
}

/// sRGB byte -> linear.
inline double srgbToLinear(uint8_t byte) {
  const double c = byte / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// Unorm8 normal component decode: b / 255 * 2 - 1.
inline double decodeNormalComponent(uint8_t byte) { return byte / 255.0 * 2.0 - 1.0; }

/// Specular power n = 2^(1 + 10 s), s in [0, 1].
inline double specularPower(double smoothness) {
  return std::exp2(TS_SPEC_POWER_MIN_LOG2 + TS_SPEC_POWER_RANGE_LOG2 * smoothness);
}

/// Sloan-Hoffman normalisation with pi folded into intensity: (n + 8) / 8.
inline double specularNormalization(double n) {
  return (n + TS_SPEC_NORM_OFFSET) / TS_SPEC_NORM_DIVISOR;
}

/// The lobe D(x), x = saturate(N.H): x^n (0 at x = 0) or the SG form exp2(k (x - 1)).
inline double specularLobe(double x, double n, SpecularModel model) {
  if (model == SpecularModel::SphericalGaussian) {
    const double k = (n + TS_SG_OFFSET) * TS_INV_LN2;
    return std::exp2(k * (x - 1.0));
  }
  return x > 0.0 ? std::pow(x, n) : 0.0;
}

/// Schlick: F0 + (1 - F0) (1 - c)^5, the fifth power by multiplication.
inline glm::dvec3 schlickFresnel(const glm::dvec3& f0, double c) {
  const double a = 1.0 - c;
  const double a2 = a * a;
  const double a5 = a2 * a2 * a;
  return f0 + (glm::dvec3(1.0) - f0) * a5;
}

/// F * K * D * saturate(N.L) for unit N, V, L: the specular factor multiplied by Li.
/// Returns 0 when |L + V|^2 < TS_MIN_HALF_LEN2 (L = -V, the half vector is undefined).
inline glm::dvec3 specularFactor(const glm::dvec3& N, const glm::dvec3& V, const glm::dvec3& L,
                                 const glm::dvec3& f0, double n, SpecularModel model) {
  const glm::dvec3 hv = L + V;
  const double h2 = glm::dot(hv, hv);
  if (h2 < TS_MIN_HALF_LEN2) return glm::dvec3(0.0);
  const glm::dvec3 H = hv / std::sqrt(h2);
  const double x = saturate(glm::dot(N, H));
  const double c = saturate(glm::dot(V, H));
  const double nl = saturate(glm::dot(N, L));
  return schlickFresnel(f0, c) * (specularNormalization(n) * specularLobe(x, n, model) * nl);
}

/// Skin diffuse factor (multiplied by Li): A q / (1 + w) + S scatter(q).
inline glm::dvec3 skinDiffuseFactor(const glm::dvec3& albedo, double m, double nl) {
  const double w = m * TS_SKIN_MAX_WRAP;
  const double q = saturate((nl + w) / (1.0 + w));
  const double W = TS_SKIN_SCATTER_WIDTH;
  const double scatter = smoothstep(0.0, W, q) * smoothstep(2.0 * W, W, q);
  const glm::dvec3 S(TS_SKIN_SCATTER_R, TS_SKIN_SCATTER_G, TS_SKIN_SCATTER_B);
  return albedo * (q / (1.0 + w)) + S * scatter;
}

/// Diffuse factor of a material (multiplied by Li). Unknown ids shade as standard.
inline glm::dvec3 diffuseFactor(uint8_t material, const glm::dvec3& albedo, double m,
                                const glm::dvec3& N, const glm::dvec3& V, const glm::dvec3& L) {
  const double nl = glm::dot(N, L);
  switch (material) {
    case TS_MATERIAL_METALLIC:
      return glm::dvec3(0.0);
    case TS_MATERIAL_SKIN:
      return skinDiffuseFactor(albedo, m, nl);
    case TS_MATERIAL_TRANSLUCENT: {
      const double y = saturate(glm::dot(V, -(L + N * TS_TRANSLUCENT_DISTORTION)));
      const double y2 = y * y;
      return albedo * saturate(nl) + albedo * ((y2 * y2 + TS_TRANSLUCENT_AMBIENT) * m);
    }
    case TS_MATERIAL_FOLIAGE:
      return albedo * (saturate(nl) + m * saturate(-nl));
    default:  // standard, emissive, unknown
      return albedo * saturate(nl);
  }
}

/// The fp16 store rule applied to a double: max(x, 0) (NaN -> 0), min(x, 65504), then one
/// round-to-nearest-even. The double is first rounded to float by round-to-odd, so storeHalf's
/// float -> half RNE rounds the double exactly once (float keeps 13 more significand bits than
/// half, so the odd sticky bit decides ties correctly and no double rounding can occur).
inline uint16_t storeHalfRounded(double x) {
  x = std::fmin(std::fmax(x, 0.0), double(kHalfMax));
  float f = static_cast<float>(x);
  if (double(f) != x) {
    if (double(f) > x) f = std::nextafter(f, 0.0f);
    f = std::bit_cast<float>(std::bit_cast<uint32_t>(f) | 1u);
  }
  return storeHalf(f);
}

}  // namespace tileshade::ref
