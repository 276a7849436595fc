// overlay_runtime/light_bounds_batch.cpp — lightTouchesRegion's rectangle and sphere tests in AVX2
// lanes, each operation the scalar code's own (compiled without FP contraction), in its order; the
// lanes gathered from the bins and compacted eight at a time.
#include "overlay_runtime/light_bounds_batch.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace tileshade {

namespace {

using V = __m256;

V add(V a, V b) { return _mm256_add_ps(a, b); }
V sub(V a, V b) { return _mm256_sub_ps(a, b); }
V mul(V a, V b) { return _mm256_mul_ps(a, b); }
V splat(float f) { return _mm256_set1_ps(f); }
// glm::max(x, y) is (x < y) ? y : x and std::max(x, y) the same; max_ps(a, b) is a > b ? a : b.
V glmMax(V x, V y) { return _mm256_max_ps(y, x); }
// glm::min(x, y) is (y < x) ? y : x; min_ps(a, b) is a < b ? a : b.
V glmMin(V x, V y) { return _mm256_min_ps(y, x); }
V absLanes(V v) { return _mm256_andnot_ps(splat(-0.0f), v); }
// glm::dot of vec3: tmp = a * b; (tmp.x + tmp.y) + tmp.z.
V dot3(V ax, V ay, V az, V bx, V by, V bz) { return add(add(mul(ax, bx), mul(ay, by)), mul(az, bz)); }
V dot3(const glm::vec3& a, V bx, V by, V bz) { return dot3(splat(a.x), splat(a.y), splat(a.z), bx, by, bz); }

// The separating-axis error scale of a region: separatedAlong's kmax (precomputed, or recomputed
// exactly as separatedAlong does for a hand-made region).
float cornerL1Max(const RegionBounds& r) {
  float kmax = r.corner_l1_max;
  if (!(kmax >= 0.0f) && !std::isnan(kmax)) {
    auto l1 = [](const glm::vec3& v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); };
    kmax = l1(r.corners[0]);
    for (int k = 1; k < 8; ++k) kmax = std::max(kmax, l1(r.corners[k]));
  }
  return kmax;
}

// cull_volume.cpp's sphereOutside(r, c, rad) in lanes: all ones where it returns true.
V sphereOutsideLanes(const RegionBounds& r, float kmax, V cx, V cy, V cz, V rad) {
  const V zero = _mm256_setzero_ps();
  const V neg_rad = _mm256_xor_ps(rad, splat(-0.0f));
  V out = zero;
  for (const glm::vec4& p : r.planes)  // planeDist(p, c) < -rad
    out = _mm256_or_ps(out, _mm256_cmp_ps(add(dot3(glm::vec3(p), cx, cy, cz), splat(p.w)), neg_rad, _CMP_LT_OQ));
  // Arvo: d = max(max(aabb_min - c, c - aabb_max), 0); dot(d, d) > rad * rad.
  const V dx = glmMax(glmMax(sub(splat(r.aabb_min.x), cx), sub(cx, splat(r.aabb_max.x))), zero);
  const V dy = glmMax(glmMax(sub(splat(r.aabb_min.y), cy), sub(cy, splat(r.aabb_max.y))), zero);
  const V dz = glmMax(glmMax(sub(splat(r.aabb_min.z), cz), sub(cz, splat(r.aabb_max.z))), zero);
  out = _mm256_or_ps(out, _mm256_cmp_ps(dot3(dx, dy, dz, dx, dy, dz), mul(rad, rad), _CMP_GT_OQ));
  // separatedAlong(r, n = c - clamp(c, aabb_min, aabb_max), a = b = c, rad).
  const V nx = sub(cx, glmMin(glmMax(cx, splat(r.aabb_min.x)), splat(r.aabb_max.x)));
  const V ny = sub(cy, glmMin(glmMax(cy, splat(r.aabb_min.y)), splat(r.aabb_max.y)));
  const V nz = sub(cz, glmMin(glmMax(cz, splat(r.aabb_min.z)), splat(r.aabb_max.z)));
  const V n2 = dot3(nx, ny, nz, nx, ny, nz);
  V support = dot3(nx, ny, nz, splat(r.corners[0].x), splat(r.corners[0].y), splat(r.corners[0].z));
  for (int k = 1; k < 8; ++k)
    support = glmMax(support, dot3(nx, ny, nz, splat(r.corners[k].x), splat(r.corners[k].y), splat(r.corners[k].z)));
  const V l1c = add(add(absLanes(cx), absLanes(cy)), absLanes(cz));
  const V err = mul(splat(1e-6f), add(splat(kmax), l1c));  // std::max(l1(a), l1(b)) with a == b
  const V gap = sub(dot3(nx, ny, nz, cx, cy, cz), support);  // std::min(n.a, n.b) with a == b
  const V bound = mul(add(rad, err), _mm256_sqrt_ps(n2));
  const V separated = _mm256_and_ps(_mm256_cmp_ps(n2, zero, _CMP_GT_OQ), _mm256_cmp_ps(gap, bound, _CMP_GT_OQ));
  return _mm256_or_ps(out, separated);
}

// Rows r[0..8) (eight lights' Inputs, eight 32-bit fields each) become columns: r[f] lane j =
// field f of light j. Bit moves only.
void transpose8x8(__m256i r[8]) {
  __m256i t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = _mm256_unpacklo_epi32(r[k], r[k + 1]);
    t[k + 1] = _mm256_unpackhi_epi32(r[k], r[k + 1]);
  }
  for (int k = 0; k < 8; k += 4) {
    u[k] = _mm256_unpacklo_epi64(t[k], t[k + 2]);
    u[k + 1] = _mm256_unpackhi_epi64(t[k], t[k + 2]);
    u[k + 2] = _mm256_unpacklo_epi64(t[k + 1], t[k + 3]);
    u[k + 3] = _mm256_unpackhi_epi64(t[k + 1], t[k + 3]);
  }
  for (int k = 0; k < 4; ++k) {
    r[k] = _mm256_permute2x128_si256(u[k], u[k + 4], 0x20);
    r[k + 4] = _mm256_permute2x128_si256(u[k], u[k + 4], 0x31);
  }
}

// For each 8-bit keep mask, the lane indices of its set bits in order (then zeros): the
// vpermd that packs a group's kept lanes to its front.
struct PackTable {
  alignas(32) uint32_t index[256][8];
  constexpr PackTable() : index{} {
    for (uint32_t m = 0; m < 256; ++m) {
      uint32_t n = 0;
      for (uint32_t j = 0; j < 8; ++j)
        if (m >> j & 1u) index[m][n++] = j;
    }
  }
};
constexpr PackTable kPack;

}  // namespace

static_assert(sizeof(LightBoundsBatch::Input) == 32, "an Input is one 8-lane row of 32-bit fields");

void LightBoundsBatch::reserve(size_t n) {
  for (std::vector<float>* v : {&cx_, &cy_, &cz_, &rad_}) v->reserve(n + 8);
  for (std::vector<int32_t>* v : {&rx0_, &ry0_, &rx1_, &ry1_}) v->reserve(n + 8);
  traits_.reserve(n + 8);
  gathered_.reserve(n);
}

LightBoundsBatch::Traits LightBoundsBatch::inputOf(const FrameLight& f, Input* in) {
  *in = Input{0.0f, 0.0f, 0.0f, 0.0f, f.rect_x0, f.rect_y0, f.rect_x1, f.rect_y1};
  Traits t;
  t.stencil_mask = f.stencil_mask;
  t.flags = uint8_t((f.num_planes > 0 ? kHasClipPlanes : 0) | (f.diffuse_only ? kDiffuseOnly : 0));
  t.kind = kScalar;
  const bool finite = f.cull_inputs_finite >= 0 ? f.cull_inputs_finite == 1 : lightCullInputsFinite(f);
  if (!finite) return t;  // lightTouchesRegion keeps it (kScalar asks it)
  if (f.type == TS_LIGHT_POINT) {
    in->cx = f.seg_a.x, in->cy = f.seg_a.y, in->cz = f.seg_a.z, in->rad = f.reach;
    t.kind = kDecidedInLanes;
  } else if (f.type == TS_LIGHT_SPOT) {
    in->cx = f.sphere_center.x, in->cy = f.sphere_center.y, in->cz = f.sphere_center.z, in->rad = f.sphere_radius;
    t.kind = kLanesThenScalar;
  }
  return t;
}

void LightBoundsBatch::resizePadded(size_t n) {
  n_ = n;
  // Every element below n + 8 is written: a load of 8 lanes from any index below n stays inside
  // and reads defined values (the padding is kScalar, never read back).
  const size_t padded = n + 8;
  for (std::vector<float>* v : {&cx_, &cy_, &cz_, &rad_}) v->resize(padded);
  for (std::vector<int32_t>* v : {&rx0_, &ry0_, &rx1_, &ry1_}) v->resize(padded);
  traits_.resize(padded);
  for (size_t i = n; i < padded; ++i) setLane(i, Input{}, Traits{});
}

void LightBoundsBatch::assign(const FrameLight* const* lights, size_t n) {
  lights_ = lights;
  resizePadded(n);
  for (size_t i = 0; i < n; ++i) {
    if (i + 8 < n) __builtin_prefetch(lights[i + 8]);  // a bin's lights are scattered: line 0, eight ahead
    Input in;
    const Traits t = inputOf(*lights[i], &in);
    setLane(i, in, t);
  }
}

void LightBoundsBatch::assignGathered(const Input* inputs, const Traits* traits, const FrameLight* const* by_index,
                                      const uint32_t* index, size_t n) {
  gathered_.resize(n);
  lights_ = gathered_.data();
  resizePadded(n);
  // Through local pointers: the pointer stores below would otherwise make the compiler reload
  // every vector's data pointer on each light.
  float *cx = cx_.data(), *cy = cy_.data(), *cz = cz_.data(), *rad = rad_.data();
  int32_t *rx0 = rx0_.data(), *ry0 = ry0_.data(), *rx1 = rx1_.data(), *ry1 = ry1_.data();
  Traits* tr = traits_.data();
  const FrameLight** lights = gathered_.data();
  size_t i = 0;
  if (transposed_gather) {
    // Eight lights at a time: each Input is one 32-byte load, and a transpose turns the eight
    // into the eight lanes arrays (instead of 64 scalar loads and stores).
    void* const columns[8] = {cx, cy, cz, rad, rx0, ry0, rx1, ry1};
    for (; i + 8 <= n; i += 8) {
      __m256i r[8];
      for (int j = 0; j < 8; ++j) {
        if (i + j + 16 < n) __builtin_prefetch(&inputs[index[i + j + 16]]);  // scattered over the frame's inputs
        const uint32_t g = index[i + j];
        r[j] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&inputs[g]));
        lights[i + j] = by_index[g];
        tr[i + j] = traits[g];
      }
      transpose8x8(r);
      for (int f = 0; f < 8; ++f) _mm256_storeu_si256(reinterpret_cast<__m256i*>(static_cast<int32_t*>(columns[f]) + i), r[f]);
    }
  }
  for (; i < n; ++i) {
    if (i + 16 < n) __builtin_prefetch(&inputs[index[i + 16]]);
    const uint32_t g = index[i];
    const Input& in = inputs[g];
    lights[i] = by_index[g];
    cx[i] = in.cx, cy[i] = in.cy, cz[i] = in.cz, rad[i] = in.rad;
    rx0[i] = in.rx0, ry0[i] = in.ry0, rx1[i] = in.rx1, ry1[i] = in.ry1, tr[i] = traits[g];
  }
}

void LightBoundsBatch::compact(const uint8_t* keep, const FrameLight* const* kept) {
  size_t m = 0, i = 0;
  if (transposed_gather) {
    // Eight lanes at a time: each array's group packed to the front by one permute and stored at
    // m (m <= i, so the store reaches only lanes of this group, already read, or earlier ones).
    int32_t* const columns[8] = {reinterpret_cast<int32_t*>(cx_.data()), reinterpret_cast<int32_t*>(cy_.data()),
                                 reinterpret_cast<int32_t*>(cz_.data()), reinterpret_cast<int32_t*>(rad_.data()),
                                 rx0_.data(), ry0_.data(), rx1_.data(), ry1_.data()};
    for (; i + 8 <= n_; i += 8) {
      uint32_t mask = 0;
      for (uint32_t j = 0; j < 8; ++j) mask |= uint32_t(keep[i + j] != 0) << j;
      const __m256i pack = _mm256_load_si256(reinterpret_cast<const __m256i*>(kPack.index[mask]));
      for (int32_t* c : columns)
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(c + m),
                            _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + i)), pack));
      for (uint32_t j = 0; j < 8; ++j) {
        traits_[m] = traits_[i + j];
        m += keep[i + j] != 0;
      }
    }
  }
  for (; i < n_; ++i) {
    if (!keep[i]) continue;
    cx_[m] = cx_[i], cy_[m] = cy_[i], cz_[m] = cz_[i], rad_[m] = rad_[i];
    rx0_[m] = rx0_[i], ry0_[m] = ry0_[i], rx1_[m] = rx1_[i], ry1_[m] = ry1_[i], traits_[m] = traits_[i];
    ++m;
  }
  for (size_t j = m; j < m + 8; ++j) setLane(j, Input{}, Traits{});  // the padding again
  lights_ = kept;
  n_ = m;
}

void LightBoundsBatch::touches(const RegionBounds& region, int x0, int y0, int x1, int y1, size_t begin, size_t end,
                               uint8_t* keep) const {
  // A region whose finiteness is unknown or false: lightTouchesRegion decides every light.
  const bool lanes_valid = region.inputs_finite == 1;
  const float kmax = cornerL1Max(region);
  const __m256i ix0 = _mm256_set1_epi32(x0), iy0 = _mm256_set1_epi32(y0);
  const __m256i ix1 = _mm256_set1_epi32(x1), iy1 = _mm256_set1_epi32(y1);
  for (size_t i = begin; i < end; i += 8) {
    auto load_i = [&](const std::vector<int32_t>& v) {
      return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v.data() + i));
    };
    // overlapsRect: rect_x0 < x1 && x0 < rect_x1 && rect_y0 < y1 && y0 < rect_y1.
    const __m256i in_rect = _mm256_and_si256(
        _mm256_and_si256(_mm256_cmpgt_epi32(ix1, load_i(rx0_)), _mm256_cmpgt_epi32(load_i(rx1_), ix0)),
        _mm256_and_si256(_mm256_cmpgt_epi32(iy1, load_i(ry0_)), _mm256_cmpgt_epi32(load_i(ry1_), iy0)));
    const unsigned rect_bits = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(in_rect)));
    unsigned outside_bits = 0;
    if (lanes_valid && rect_bits != 0)
      outside_bits = unsigned(_mm256_movemask_ps(sphereOutsideLanes(region, kmax, _mm256_loadu_ps(cx_.data() + i),
                                                                    _mm256_loadu_ps(cy_.data() + i),
                                                                    _mm256_loadu_ps(cz_.data() + i),
                                                                    _mm256_loadu_ps(rad_.data() + i))));
    const size_t lanes = std::min<size_t>(8, end - i);
    for (size_t j = 0; j < lanes; ++j) {
      uint8_t k = 0;
      if (rect_bits >> j & 1u) {
        const int32_t kind = lanes_valid ? traits_[i + j].kind : kScalar;
        const bool outside = outside_bits >> j & 1u;
        if (kind == kDecidedInLanes)
          k = !outside;
        else if (kind == kLanesThenScalar)
          k = !outside && spotConeTouchesRegion(*lights_[i + j], region);
        else
          k = lightTouchesRegion(*lights_[i + j], region);
      }
      keep[i + j - begin] = k;
    }
  }
}

}  // namespace tileshade
