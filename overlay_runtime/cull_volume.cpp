// overlay_runtime/cull_volume.cpp — region bounds (frustum slice, AABB, sphere) and conservative light tests.
#include "overlay_runtime/cull_volume.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <immintrin.h>

namespace tileshade {

namespace {

// The float after f toward -infinity / +infinity (std::nextafter's value, without the library
// call; f is neither NaN nor the infinity it moves toward).
float nextDown(float f) {
  uint32_t b = std::bit_cast<uint32_t>(f);
  b = f > 0.0f ? b - 1u : f == 0.0f ? 0x80000001u : b + 1u;
  return std::bit_cast<float>(b);
}
float nextUp(float f) {
  uint32_t b = std::bit_cast<uint32_t>(f);
  b = f < 0.0f ? b - 1u : f == 0.0f ? 1u : b + 1u;
  return std::bit_cast<float>(b);
}

// Rounds a double to the nearest float no greater (down) / no smaller (up) than it.
float roundDown(double v) {
  const float f = float(v);
  return double(f) > v ? nextDown(f) : f;
}
float roundUp(double v) {
  const float f = float(v);
  return double(f) < v ? nextUp(f) : f;
}

bool regionFinite(const RegionBounds& r);  // below, with the other finiteness helpers

// The eight corners in structure-of-arrays form, two 4-lane vectors per axis (corner k in lane
// k & 3 of vector k >> 2), for the bounding sphere's searches.
struct CornerLanes {
  __m256d x[2], y[2], z[2];
};

double horizontalMax(__m256d v) {
  const __m128d m = _mm_max_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_max_sd(m, _mm_unpackhi_pd(m, m)));
}
double horizontalMin(__m256d v) {
  const __m128d m = _mm_min_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_min_sd(m, _mm_unpackhi_pd(m, m)));
}

// max over the corners of |c_k - p|^2.
double maxCornerDistance2(const CornerLanes& c, const glm::dvec3& p) {
  __m256d m[2];
  for (int h = 0; h < 2; ++h) {
    const __m256d dx = _mm256_sub_pd(c.x[h], _mm256_set1_pd(p.x)), dy = _mm256_sub_pd(c.y[h], _mm256_set1_pd(p.y)),
                  dz = _mm256_sub_pd(c.z[h], _mm256_set1_pd(p.z));
    m[h] = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
  }
  return horizontalMax(_mm256_max_pd(m[0], m[1]));
}

}  // namespace

// Corner k: x edge (k & 1 ? x1 : x0), y edge (k & 2 ? y1 : y0), depth (k & 4 ? zmax : zmin).
// Planes come from the NDC planes x = X, y = Y, z = Z pulled back through relative -> clip, so they
// stay exact for a flat slice (zmin == zmax) and for any projective (incl. orthographic) camera.
RegionBounds regionBounds(const CameraRelative& camera, int width, int height, int x0, int y0,
                          int x1, int y1, uint32_t zmin, uint32_t zmax) {
  if (zmin > zmax) std::swap(zmin, zmax);
  const glm::dmat4& inv = camera.ndc_to_relative;
  // camera-relative -> clip (cached by makeCameraRelative; computed for hand-made cameras)
  const glm::dmat4 fwd = camera.relative_to_ndc != glm::dmat4(0.0) ? camera.relative_to_ndc : glm::inverse(inv);
  const double X[2] = {2.0 * x0 / width - 1.0, 2.0 * x1 / width - 1.0};
  const double Y[2] = {1.0 - 2.0 * y0 / height, 1.0 - 2.0 * y1 / height};  // Y[0] >= Y[1]
  const double Z[2] = {double(zmin) / kDepth24Scale, double(zmax) / kDepth24Scale};

  RegionBounds rb;
  // inv * (X, Y, Z, 1) is linear in each coordinate: per component, corner k's value is
  // (x term + y term) + z term, eight corners in two 4-lane vectors (corners 0-3 at zmin, 4-7 at
  // zmax; lane k & 3: bit 0 x1, bit 1 y1).
  __m256d comp[4][2];
  for (int r = 0; r < 4; ++r) {
    const double x0t = inv[0][r] * X[0], x1t = inv[0][r] * X[1], y0t = inv[1][r] * Y[0], y1t = inv[1][r] * Y[1];
    const __m256d xy = _mm256_add_pd(_mm256_set_pd(x1t, x0t, x1t, x0t), _mm256_set_pd(y1t, y1t, y0t, y0t));
    comp[r][0] = _mm256_add_pd(xy, _mm256_set1_pd(inv[2][r] * Z[0] + inv[3][r]));
    comp[r][1] = _mm256_add_pd(xy, _mm256_set1_pd(inv[2][r] * Z[1] + inv[3][r]));
  }
  CornerLanes lanes;
  for (int h = 0; h < 2; ++h) {
    const __m256d iw = _mm256_div_pd(_mm256_set1_pd(1.0), comp[3][h]);
    lanes.x[h] = _mm256_mul_pd(comp[0][h], iw);
    lanes.y[h] = _mm256_mul_pd(comp[1][h], iw);
    lanes.z[h] = _mm256_mul_pd(comp[2][h], iw);
  }
  alignas(32) double cx[8], cy[8], cz[8];
  for (int h = 0; h < 2; ++h) {
    _mm256_store_pd(cx + 4 * h, lanes.x[h]);
    _mm256_store_pd(cy + 4 * h, lanes.y[h]);
    _mm256_store_pd(cz + 4 * h, lanes.z[h]);
  }
  for (int k = 0; k < 8; ++k) rb.corners[k] = glm::vec3(float(cx[k]), float(cy[k]), float(cz[k]));
  // A NaN corner (a degenerate camera) can leave the lanes' minima and maxima finite without the
  // other corners (vector min and max return their second operand on NaN): such a region is
  // marked not finite below, so every light is kept.
  bool corner_nan = false;
  for (int h = 0; h < 2; ++h) {
    const __m256d unordered = _mm256_or_pd(_mm256_cmp_pd(lanes.x[h], lanes.y[h], _CMP_UNORD_Q),
                                           _mm256_cmp_pd(lanes.z[h], lanes.z[h], _CMP_UNORD_Q));
    corner_nan |= _mm256_movemask_pd(unordered) != 0;
  }
  auto minOf = [](const __m256d (&v)[2]) { return horizontalMin(_mm256_min_pd(v[0], v[1])); };
  auto maxOf = [](const __m256d (&v)[2]) { return horizontalMax(_mm256_max_pd(v[0], v[1])); };
  auto quarterSum = [](__m256d v) {  // (v0 + v1 + v2 + v3) / 4
    const __m128d s2 = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_add_sd(s2, _mm_unpackhi_pd(s2, s2))) * 0.25;
  };
  const glm::dvec3 lo(minOf(lanes.x), minOf(lanes.y), minOf(lanes.z)), hi(maxOf(lanes.x), maxOf(lanes.y), maxOf(lanes.z));
  const glm::dvec3 near_c(quarterSum(lanes.x[0]), quarterSum(lanes.y[0]), quarterSum(lanes.z[0]));
  const glm::dvec3 far_c(quarterSum(lanes.x[1]), quarterSum(lanes.y[1]), quarterSum(lanes.z[1]));
  const glm::dvec3 centroid = (near_c + far_c) * 0.5;
  rb.aabb_min = glm::vec3(roundDown(lo.x), roundDown(lo.y), roundDown(lo.z));
  rb.aabb_max = glm::vec3(roundUp(hi.x), roundUp(hi.y), roundUp(hi.z));

  // Rows of the clip transform; w > 0 in front of a perspective camera, but take the sign from the
  // region itself so any convention works.
  glm::dvec4 row[4];
  for (int r = 0; r < 4; ++r) row[r] = glm::dvec4(fwd[0][r], fwd[1][r], fwd[2][r], fwd[3][r]);
  const double w_centroid = glm::dot(row[3], glm::dvec4(centroid, 1.0));
  const double s = w_centroid < 0.0 ? -1.0 : 1.0;
  const glm::dvec4 raw[6] = {
      row[0] - X[0] * row[3], X[1] * row[3] - row[0],  // left (x >= X0), right (x <= X1)
      Y[0] * row[3] - row[1], row[1] - Y[1] * row[3],  // top (y <= Y0), bottom (y >= Y1)
      row[2] - Z[0] * row[3], Z[1] * row[3] - row[2],  // near (z >= Zmin), far (z <= Zmax)
  };
  const double extent = glm::length(hi - lo) + glm::length(centroid);
  for (int i = 0; i < 6; ++i) {
    glm::dvec4 p = raw[i] * s;
    const double len = glm::length(glm::dvec3(p));
    // One division; a subnormal length (no DAZ on the setup's thread) divides, where 1 / len
    // would overflow.
    if (len >= std::numeric_limits<double>::min() && std::isfinite(len))
      p *= 1.0 / len;
    else if (len > 0.0 && std::isfinite(len))
      p /= len;
    // The centroid fixes the sign wherever it is clearly off the plane (not for a flat slice's
    // near/far planes, which pass through it: those keep the orientation from the w sign).
    const double dc = glm::dot(glm::dvec3(p), centroid) + p.w;
    if (dc < -1e-9 * extent) p = -p;
    rb.planes[i] = glm::vec4(p);
  }

  // Bounding sphere: the best of the AABB centre and points on the near-face-centre to
  // far-face-centre segment (where the minimal sphere of a frustum slice lies); radius measured
  // from the float centre to the double corners and rounded up, so it bounds the exact corners.
  glm::dvec3 best = (lo + hi) * 0.5;
  double best_r2 = maxCornerDistance2(lanes, best);
  // Along p(t) = near_c + t d, |c_k - p(t)|^2 = a_k + b_k t + |d|^2 t^2: the squared max distance
  // is a common parabola plus the upper envelope of eight lines, convex in t, so a golden-section
  // search on that form finds its minimum (one evaluation of 8 multiply-adds per step, in two
  // 4-lane vectors, no division). Any centre gives a valid sphere; this one is near-minimal.
  const glm::dvec3 d = far_c - near_c;
  const double d2 = glm::dot(d, d);
  __m256d a[2], b[2];
  for (int h = 0; h < 2; ++h) {
    const __m256d ex = _mm256_sub_pd(lanes.x[h], _mm256_set1_pd(near_c.x)),
                  ey = _mm256_sub_pd(lanes.y[h], _mm256_set1_pd(near_c.y)),
                  ez = _mm256_sub_pd(lanes.z[h], _mm256_set1_pd(near_c.z));
    a[h] = _mm256_fmadd_pd(ez, ez, _mm256_fmadd_pd(ey, ey, _mm256_mul_pd(ex, ex)));
    const __m256d ed = _mm256_fmadd_pd(ez, _mm256_set1_pd(d.z),
                                       _mm256_fmadd_pd(ey, _mm256_set1_pd(d.y), _mm256_mul_pd(ex, _mm256_set1_pd(d.x))));
    b[h] = _mm256_mul_pd(_mm256_set1_pd(-2.0), ed);
  }
  auto envelope = [&](double t) {
    const __m256d tv = _mm256_set1_pd(t);
    return horizontalMax(_mm256_max_pd(_mm256_fmadd_pd(b[0], tv, a[0]), _mm256_fmadd_pd(b[1], tv, a[1]))) + d2 * t * t;
  };
  constexpr double kGolden = 0.6180339887498949;  // (sqrt(5) - 1) / 2
  double ta = 0.0, tb = 1.0, t1 = 1.0 - kGolden, t2 = kGolden;
  double f1 = envelope(t1), f2 = envelope(t2);
  for (int it = 0; it < 10; ++it) {  // the bracket shrinks to 0.618^10 < 1%
    if (f1 < f2) {
      tb = t2, t2 = t1, f2 = f1;
      t1 = tb - kGolden * (tb - ta);
      f1 = envelope(t1);
    } else {
      ta = t1, t1 = t2, f1 = f2;
      t2 = ta + kGolden * (tb - ta);
      f2 = envelope(t2);
    }
  }
  const glm::dvec3 cand = near_c + d * (0.5 * (ta + tb));
  if (maxCornerDistance2(lanes, cand) < best_r2) best = cand;
  rb.center = glm::vec3(best);
  rb.radius = roundUp(std::sqrt(maxCornerDistance2(lanes, glm::dvec3(rb.center))));
  rb.inputs_finite = !corner_nan && regionFinite(rb) ? 1 : 0;
  // Exactly separatedAlong's former per-test maximum (same order, so NaN corners give the same).
  auto l1_of = [](const glm::vec3& v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); };
  float kmax = l1_of(rb.corners[0]);
  for (int k = 1; k < 8; ++k) kmax = std::max(kmax, l1_of(rb.corners[k]));
  rb.corner_l1_max = kmax;
  return rb;
}

namespace {

// Every float in the region and light that a test reads is finite (x - x == 0 fails for NaN/Inf).
bool finite(const glm::vec3& v) { return (v.x - v.x) + (v.y - v.y) + (v.z - v.z) == 0.0f; }
bool finite(float v) { return v - v == 0.0f; }

bool regionFinite(const RegionBounds& r) {
  return finite(r.aabb_min) && finite(r.aabb_max) && finite(r.center) && finite(r.radius);
}

float planeDist(const glm::vec4& p, const glm::vec3& x) { return glm::dot(glm::vec3(p), x) + p.w; }

// Sphere outside some region plane (a NaN distance never rejects).
bool sphereOutsidePlanes(const RegionBounds& r, const glm::vec3& c, float rad) {
  bool out = false;
  for (const glm::vec4& p : r.planes) out |= planeDist(p, c) < -rad;
  return out;
}

// Arvo: squared distance from c to the region AABB.
float aabbDist2(const RegionBounds& r, const glm::vec3& c) {
  const glm::vec3 d = glm::max(glm::max(r.aabb_min - c, c - r.aabb_max), glm::vec3(0.0f));
  return glm::dot(d, d);
}

float l1(const glm::vec3& v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); }

// Separating axis n: min over [a, b] of n.x minus max over the region corners of n.x, against
// rad |n| (any n bounds the distance between the sets from below; n == 0 never separates). The
// corner maximising n.x may be far from the light, so the float error of the dot products
// (~3e-7 of the magnitudes involved) is added to the bound.
bool separatedAlong(const RegionBounds& r, const glm::vec3& n, const glm::vec3& a, const glm::vec3& b, float rad) {
  const float n2 = glm::dot(n, n);
  if (!(n2 > 0.0f)) return false;
  float support = glm::dot(n, r.corners[0]);
  for (int k = 1; k < 8; ++k) support = std::max(support, glm::dot(n, r.corners[k]));
  float kmax = r.corner_l1_max;  // precomputed by regionBounds (the same maximum)
  if (!(kmax >= 0.0f) && !std::isnan(kmax)) {
    kmax = l1(r.corners[0]);
    for (int k = 1; k < 8; ++k) kmax = std::max(kmax, l1(r.corners[k]));
  }
  const float err = 1e-6f * (kmax + std::max(l1(a), l1(b)));
  return std::min(glm::dot(n, a), glm::dot(n, b)) - support > (rad + err) * std::sqrt(n2);
}

// Planes, Arvo, and the axis from the closest AABB point (tighter than Arvo for slanted frusta).
bool sphereOutside(const RegionBounds& r, const glm::vec3& c, float rad) {
  if (sphereOutsidePlanes(r, c, rad) || aabbDist2(r, c) > rad * rad) return true;
  return separatedAlong(r, c - glm::clamp(c, r.aabb_min, r.aabb_max), c, c, rad);
}

// Segment [a, b] grown by rad vs the region: per plane (exact for a capsule), the grown segment
// AABB vs the region AABB, and a separating axis along the direction between the closest points
// found by a few alternating projections (any axis gives a valid lower bound on the distance).
bool capsuleOutside(const RegionBounds& r, const glm::vec3& a, const glm::vec3& b, float rad) {
  bool out = false;
  for (const glm::vec4& p : r.planes) out |= planeDist(p, a) < -rad && planeDist(p, b) < -rad;
  const glm::vec3 smin = glm::min(a, b) - rad, smax = glm::max(a, b) + rad;
  out |= glm::any(glm::lessThan(smax, r.aabb_min)) || glm::any(glm::greaterThan(smin, r.aabb_max));
  if (out) return true;
  const glm::vec3 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float inv_len2 = len2 > 0.0f ? 1.0f / len2 : 0.0f;
  glm::vec3 q = glm::clamp((a + b) * 0.5f, r.aabb_min, r.aabb_max), p = a;
  for (int it = 0; it < 3; ++it) {
    const float t = glm::clamp(glm::dot(q - a, ab) * inv_len2, 0.0f, 1.0f);
    p = a + ab * t;
    q = glm::clamp(p, r.aabb_min, r.aabb_max);
  }
  return separatedAlong(r, p - q, a, b, rad);
}

// Wronski, "Cull that cone!" (SHADING_REFERENCE 3.5), against the region's bounding sphere
// grown by `margin`; valid for half-angles below 90 degrees. Then the same three planes (the
// tangent plane along the generator facing the region centre, the cap plane at h = reach, the apex
// plane) against the region's corners, the finite cone's AABB (apex and base disk, which contain
// the spherical sector) against the region AABB, and each region plane against that cone.
bool coneOutside(const FrameLight& l, const RegionBounds& r) {
  const glm::vec3 o = l.seg_a, d = l.spot_axis;
  const float cos_t = l.spot_cos_outer, sin_t = l.spot_sin_outer, h = l.reach, m = l.margin;
  const glm::vec3 v = r.center - o;
  const float v1 = glm::dot(v, d);
  // The radial part, orthogonalised twice: sqrt(|v|^2 - v1^2) loses ~sqrt(eps) |v| to cancellation.
  glm::vec3 u = v - d * v1;
  u -= d * glm::dot(u, d);
  const float radial = std::sqrt(glm::dot(u, u));
  const float rho = r.radius + m + 1e-6f * l1(v);
  if (cos_t * radial - v1 * sin_t > rho || v1 > rho + h || v1 < -rho) return true;

  // Unit e perpendicular to d (towards the region centre when it is off the axis): the tangent
  // plane along the generator in direction e bounds the cone whatever e is.
  const glm::vec3 e = radial > 0.0f ? u / radial : glm::vec3(0.0f);
  const glm::vec3 tangent = e * cos_t - d * sin_t;
  float t_min = std::numeric_limits<float>::infinity(), a_min = t_min, a_max = -t_min, wmax = 0.0f;
  for (const glm::vec3& k : r.corners) {
    const glm::vec3 w = k - o;
    t_min = std::min(t_min, glm::dot(tangent, w));
    const float ax = glm::dot(d, w);
    a_min = std::min(a_min, ax);
    a_max = std::max(a_max, ax);
    wmax = std::max(wmax, l1(w));
  }
  const float tol = m + 1e-6f * wmax;
  if ((radial > 0.0f && t_min > tol) || a_min > h + tol || a_max < -tol) return true;

  const float base_r = h * sin_t / cos_t;
  const glm::vec3 base = o + d * h;
  const glm::vec3 ext = base_r * glm::sqrt(glm::max(glm::vec3(0.0f), 1.0f - d * d));
  const glm::vec3 cmin = glm::min(o, base - ext) - m, cmax = glm::max(o, base + ext) + m;
  if (glm::any(glm::lessThan(cmax, r.aabb_min)) || glm::any(glm::greaterThan(cmin, r.aabb_max))) return true;
  const float scale = l1(o) + h + base_r;
  bool out = false;
  for (const glm::vec4& p : r.planes) {
    const glm::vec3 n(p);
    const float nd = glm::dot(n, d);
    const float rim = base_r * std::sqrt(std::max(0.0f, glm::dot(n, n) - nd * nd));
    out |= std::max(planeDist(p, o), planeDist(p, base) + rim) < -(m + 1e-6f * (scale + std::fabs(p.w)));
  }
  return out;
}

}  // namespace

bool lightCullInputsFinite(const FrameLight& light) {
  return finite(light.seg_a) && finite(light.seg_b) && finite(light.sphere_center) && finite(light.reach) &&
         finite(light.sphere_radius) && finite(light.margin);
}

bool spotConeTouchesRegion(const FrameLight& light, const RegionBounds& region) {
  return !(light.spot_cos_outer > 0.0f && finite(light.spot_axis) && finite(light.spot_cos_outer) &&
           finite(light.spot_sin_outer) && coneOutside(light, region));
}

bool lightTouchesRegion(const FrameLight& light, const RegionBounds& region) {
  // The finiteness of each side is computed once when it was made (prepareFrame, regionBounds).
  const bool light_finite =
      light.cull_inputs_finite >= 0 ? light.cull_inputs_finite == 1 : lightCullInputsFinite(light);
  const bool region_finite = region.inputs_finite >= 0 ? region.inputs_finite == 1 : regionFinite(region);
  if (!light_finite || !region_finite) return true;
  switch (light.type) {
    case TS_LIGHT_POINT:
      return !sphereOutside(region, light.seg_a, light.reach);
    case TS_LIGHT_SPOT:
      return !sphereOutside(region, light.sphere_center, light.sphere_radius) && spotConeTouchesRegion(light, region);
    case TS_LIGHT_LINE:
      return !capsuleOutside(region, light.seg_a, light.seg_b, light.reach);
    default:
      return true;
  }
}

PlaneCoverage clipPlaneCoverage(const FrameLight& light, const RegionBounds& region) {
  const int n = std::min(light.num_planes, int(light.planes.size()));
  if (n <= 0) return PlaneCoverage::None;
  glm::vec3 amax(0.0f);
  for (const glm::vec3& k : region.corners) amax = glm::max(amax, glm::abs(k));
  bool all_inside = true;
  for (int i = 0; i < n; ++i) {
    const glm::vec4& p = light.planes[size_t(i)];
    // The kernel evaluates ((a x + b y) + c z) + d in float at positions with ~1e-6 relative error.
    const float margin = 1e-4f * (glm::dot(glm::abs(glm::vec3(p)), amax) + std::fabs(p.w)) + 1e-6f;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const glm::vec3& k : region.corners) {
      const float v = planeDist(p, k);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (!(finite(lo) && finite(hi) && finite(margin))) return PlaneCoverage::Partial;
    if (hi < -margin) return PlaneCoverage::AllOutside;
    all_inside &= lo > margin;
  }
  return all_inside ? PlaneCoverage::AllInside : PlaneCoverage::Partial;
}

}  // namespace tileshade
