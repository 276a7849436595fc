// tests/test_kernel_math.cpp — the kernel's own exp2, log2, rsqrt, pow and fp16 pack against libm
// and the host's store rule.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "master_shader/kernel_math.h"
#include "master_shader/shading_constants.h"
#include "scene/hdr_image.h"

namespace {

// Applies a 16-lane kernel function to a list of scalars.
template <typename F>
std::vector<float> applyLanes(const std::vector<float>& in, F f) {
  std::vector<float> out(in.size());
  for (size_t i = 0; i < in.size(); i += 16) {
    vf v = vsplat(1.0f);
    for (size_t k = 0; k < 16 && i + k < in.size(); ++k) v[k] = in[i + k];
    const vf r = f(v);
    for (size_t k = 0; k < 16 && i + k < in.size(); ++k) out[i + k] = r[k];
  }
  return out;
}

std::vector<float> logSpaced(double lo, double hi, int n) {
  std::vector<float> v;
  for (int i = 0; i < n; ++i) v.push_back(float(lo * std::pow(hi / lo, double(i) / (n - 1))));
  return v;
}

double relErr(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

}  // namespace

TEST_CASE("kernel exp2 matches libm within 2e-7 relative over the normal range", "[kernel-math]") {
  std::vector<float> x;
  for (int i = 0; i <= 200000; ++i) x.push_back(float(-125.9 + 252.8 * i / 200000.0));
  const auto y = applyLanes(x, ts_exp2);
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) worst = std::max(worst, relErr(y[i], std::exp2(double(x[i]))));
  INFO("worst relative error " << worst);
  CHECK(worst < 2e-7);
}

TEST_CASE("kernel exp2 clamps its input: underflow 0, overflow Inf, NaN stays NaN", "[kernel-math]") {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const auto y = applyLanes({-126.5f, -1000.0f, -inf, 128.0f, 1e30f, inf, nan, 0.0f}, ts_exp2);
  CHECK(y[0] == 0.0f);
  CHECK(y[1] == 0.0f);
  CHECK(y[2] == 0.0f);
  CHECK(std::isinf(y[3]));
  CHECK(std::isinf(y[4]));
  CHECK(std::isinf(y[5]));
  CHECK(std::isnan(y[6]));
  CHECK(y[7] == 1.0f);
}

TEST_CASE("kernel log2 matches libm within 4e-7 relative, also near 1", "[kernel-math]") {
  std::vector<float> x = logSpaced(1e-37, 1e37, 100000);
  for (int i = 1; i < 5000; ++i) {  // around 1, where pow(x, 2048) is most sensitive
    x.push_back(1.0f + float(i) * 1e-6f);
    x.push_back(1.0f - float(i) * 1e-6f);
  }
  const auto y = applyLanes(x, ts_log2);
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double want = std::log2(double(x[i]));
    if (want != 0.0) worst = std::max(worst, relErr(y[i], want));
  }
  INFO("worst relative error " << worst);
  CHECK(worst < 4e-7);
}

TEST_CASE("kernel log2 special values: 0 -> -Inf, negative and NaN -> NaN, Inf -> Inf", "[kernel-math]") {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const auto y = applyLanes({0.0f, -0.0f, -1.0f, nan, inf, 1.0f, 1e-40f}, ts_log2);
  CHECK((std::isinf(y[0]) && y[0] < 0));
  CHECK((std::isinf(y[1]) && y[1] < 0));
  CHECK(std::isnan(y[2]));
  CHECK(std::isnan(y[3]));
  CHECK((std::isinf(y[4]) && y[4] > 0));
  CHECK(y[5] == 0.0f);
  CHECK((std::isinf(y[6]) && y[6] < 0));  // denormals read as zero
}

TEST_CASE("kernel rsqrt (sqrt then divide) is within 1.5e-7 of 1/sqrt over the normal range", "[kernel-math]") {
  const std::vector<float> x = logSpaced(1e-37, 1e37, 200000);
  const auto y = applyLanes(x, ts_rsqrt);
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) worst = std::max(worst, relErr(y[i], 1.0 / std::sqrt(double(x[i]))));
  INFO("worst relative error " << worst);
  CHECK(worst < 1.5e-7);
}

TEST_CASE("kernel rsqrt guards zero, Inf and negative inputs", "[kernel-math]") {
  const float inf = std::numeric_limits<float>::infinity();
  const auto y = applyLanes({0.0f, 1e-40f, inf, -4.0f, 4.0f}, ts_rsqrt);
  CHECK((std::isinf(y[0]) && y[0] > 0));
  CHECK((std::isinf(y[1]) && y[1] > 0));
  CHECK(y[2] == 0.0f);
  CHECK(std::isnan(y[3]));
  CHECK(y[4] == Approx(0.5).epsilon(1e-7));
}

TEST_CASE("kernel pow_unit keeps the n = 2048 lobe within 1e-4 relative of double pow", "[kernel-math]") {
  for (float n : {2.0f, 10.0f, 64.0f, 2048.0f}) {
    std::vector<float> x;
    for (int i = 0; i <= 20000; ++i) x.push_back(float(1.0 - std::pow(double(i) / 20000.0, 3.0)));
    const auto y = applyLanes(x, [n](vf v) { return ts_pow_unit(v, vsplat(n)); });
    double worst = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double want = std::pow(double(x[i]), double(n));
      if (want > 1e-30) worst = std::max(worst, relErr(y[i], want));
    }
    INFO("n = " << n << " worst relative error " << worst);
    CHECK(worst < 1e-4);
  }
  const auto z = applyLanes({0.0f, 1.0f}, [](vf v) { return ts_pow_unit(v, vsplat(2048.0f)); });
  CHECK(z[0] == 0.0f);
  CHECK(z[1] == 1.0f);
}

TEST_CASE("kernel lobe cut: every N.H below it gives a lobe of exactly 0, for every smoothness byte, pow (every tier) and SG; the cut sits at t = -127", "[kernel-math]") {
  // Both ways the kernel gets n from the smoothness byte: the host's table (double exp2) and the
  // computed path (the kernel's exp2 of the same affine map).
  std::vector<float> powers;
  for (int b = 0; b < 256; ++b) {
    powers.push_back(float(std::exp2(TS_SPEC_POWER_MIN_LOG2 + TS_SPEC_POWER_RANGE_LOG2 * (b / 255.0))));
    const vf computed = ts_exp2(vfma(vsplat(float(b)) * vsplat(1.0f / 255.0f), vsplat(float(TS_SPEC_POWER_RANGE_LOG2)),
                                     vsplat(float(TS_SPEC_POWER_MIN_LOG2))));
    powers.push_back(computed[0]);
  }
  enum Lobe { kPow, kFastPow, kPrevPow, kSg, kLobes };
  size_t nonzero_below[kLobes] = {0, 0, 0, 0}, checked[kLobes] = {0, 0, 0, 0};
  for (const float n : powers) {
    const float cut = ts_pow_unit_zero_below(vsplat(n))[0];
    // The cut is where the exact exponent n log2 x is -127 (within rounding): below -126, where
    // the lobe underflows to 0, by a margin of 1.
    INFO("n = " << n << " cut " << cut);
    CHECK(double(n) * std::log2(double(cut)) == Approx(-127.0).epsilon(1e-5));
    const float k = (n + float(TS_SG_OFFSET)) * float(TS_INV_LN2);
    const float sg_cut = ts_sg_zero_below(vsplat(k))[0];
    if (sg_cut > 0.0f) CHECK(double(k) * (double(sg_cut) - 1.0) == Approx(-127.0).epsilon(1e-5));
    for (int lobe = 0; lobe < kLobes; ++lobe) {
      // The 4096 floats just below the cut, and 512 spread down to 0.
      const float c = lobe == kSg ? sg_cut : cut;
      if (!(c > 0.0f)) continue;
      std::vector<float> x;
      float v = c;
      for (int i = 0; i < 4096; ++i) x.push_back(v = std::nextafter(v, 0.0f));
      for (int i = 1; i <= 512; ++i) x.push_back(c * float(i) / 513.0f);
      const auto y = applyLanes(x, [&](vf xv) {
        if (lobe == kSg) return ts_exp2(vsplat(k) * (xv - vsplat(1.0f)));
        if (lobe == kPrevPow) return ts_pow_unit_prev(xv, vsplat(n));
        return lobe == kFastPow ? ts_pow_unit_fast(xv, vsplat(n)) : ts_pow_unit(xv, vsplat(n));
      });
      for (const float r : y) nonzero_below[lobe] += !(r == 0.0f && !std::signbit(r));
      checked[lobe] += y.size();
    }
  }
  for (int lobe = 0; lobe < kLobes; ++lobe) {
    INFO((lobe == kPow ? "pow" : lobe == kFastPow ? "fast pow" : lobe == kPrevPow ? "pre-s18 pow" : "sg") << ": "
                                                                                                  << checked[lobe]
                                                                                                  << " lobes below their cut");
    CHECK(checked[lobe] > (lobe == kSg ? 100u : 2u * 256u) * 4096u);  // SG: k below 127 has no cut above 0
    CHECK(nonzero_below[lobe] == 0);
  }
}

TEST_CASE("kernel fp16 pack equals the host store rule bit for bit", "[kernel-math]") {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> x = {nan, -nan, inf, -inf, -1.0f, -0.0f, 0.0f, 65504.0f, 65519.0f, 65520.0f,
                          1e10f, 5.96e-8f, 2.9e-8f, 6.1e-5f, 1.0f, 0.1f, 3.14159f};
  for (uint32_t b = 0; b < 0xFFFFFFFFu - 4099; b += 4099) {
    float f;
    std::memcpy(&f, &b, 4);
    x.push_back(f);
  }
  std::vector<float> in(x.size());
  size_t mismatches = 0;
  for (size_t i = 0; i < x.size(); i += 16) {
    vf v = vsplat(0.0f);
    for (size_t k = 0; k < 16 && i + k < x.size(); ++k) v[k] = x[i + k];
    const vh h = ts_pack_half(v);
    for (size_t k = 0; k < 16 && i + k < x.size(); ++k) {
      uint16_t bits;
      _Float16 hk = h[k];
      std::memcpy(&bits, &hk, 2);
      if (bits != tileshade::storeHalf(x[i + k])) ++mismatches;
      if ((bits & 0x7C00u) == 0x7C00u) ++mismatches;  // never Inf or NaN
    }
  }
  CHECK(mismatches == 0);
}
