// cli/cmd_math_accuracy.cpp — `tileshade math-accuracy`: the kernel's exp2, log2, pow and rsqrt against double (max ULP, max rel, ns per call), in the style of SLEEF's tables.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "scene/worker_count.h"
// The kernel is compiled with -ffp-contract=off (master_shader/CMakeLists.txt): so is its math here.
#pragma clang fp contract(off)
#include "master_shader/kernel_math.h"

namespace tileshade::cli {

namespace {

constexpr float floatOf(uint32_t bits) { return std::bit_cast<float>(bits); }
constexpr uint32_t bitsOf(float f) { return std::bit_cast<uint32_t>(f); }

// ULP of the float nearest to `want` (the spacing of floats in its binade).
double ulpAt(double want) {
  const double a = std::fabs(want);
  if (a < 1.1754943508222875e-38) return std::ldexp(1.0, -149);
  int e;
  std::frexp(a, &e);
  return std::ldexp(1.0, e - 24);
}

struct Accuracy {
  double max_ulp = 0, max_rel = 0, worst_x = 0;
  uint64_t count = 0;
};

// Every float whose bits lie in [lo_bits, hi_bits] (a contiguous range of one sign), 16 lanes at a
// time, split over the cores.
Accuracy exhaustive(uint32_t lo_bits, uint32_t hi_bits, const std::function<vf(vf)>& f, double (*want)(double),
                    double rel_floor) {
  const unsigned cores = unsigned(workerCount(0));
  std::vector<Accuracy> part(cores);
  std::vector<std::thread> threads;
  const uint64_t total = uint64_t(hi_bits) - lo_bits + 1;
  for (unsigned t = 0; t < cores; ++t)
    threads.emplace_back([&, t] {
      Accuracy& a = part[t];
      const uint64_t begin = lo_bits + total * t / cores, end = lo_bits + total * (t + 1) / cores;
      for (uint64_t b = begin; b < end; b += 16) {
        vf x;
        for (int k = 0; k < 16; ++k) x[k] = floatOf(uint32_t(std::min<uint64_t>(b + uint64_t(k), end - 1)));
        const vf y = f(x);
        for (int k = 0; k < 16 && b + uint64_t(k) < end; ++k) {
          const double w = want(double(x[k]));
          const double d = std::fabs(double(y[k]) - w);
          const double ulp = d / ulpAt(w);
          if (ulp > a.max_ulp) {
            a.max_ulp = ulp;
            a.worst_x = x[k];
          }
          if (std::fabs(w) >= rel_floor) a.max_rel = std::max(a.max_rel, d / std::fabs(w));
          ++a.count;
        }
      }
    });
  for (std::thread& th : threads) th.join();
  Accuracy r;
  for (const Accuracy& a : part) {
    if (a.max_ulp > r.max_ulp) {
      r.max_ulp = a.max_ulp;
      r.worst_x = a.worst_x;
    }
    r.max_rel = std::max(r.max_rel, a.max_rel);
    r.count += a.count;
  }
  return r;
}

double nsPerCall(const std::function<vf(vf)>& f, float lo, float hi) {
  std::vector<vf> in(4096);
  for (size_t i = 0; i < in.size(); ++i)
    for (int k = 0; k < 16; ++k) in[i][k] = lo + (hi - lo) * float((i * 16 + size_t(k)) % 9973) / 9973.0f;
  vf sink = vsplat(0.0f);
  double best = 1e300;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int pass = 0; pass < 20; ++pass)
      for (const vf& v : in) sink = sink + f(v);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, s * 1e9 / (20.0 * double(in.size()) * 16.0));
  }
  volatile float keep = sink[0];
  (void)keep;
  return best;
}

double exp2d(double x) { return std::exp2(x); }
double log2d(double x) { return std::log2(x); }
double rsqrtd(double x) { return 1.0 / std::sqrt(x); }

}  // namespace

int runMathAccuracy(const Argv& argv) {
  const CommandSpec spec{
      "math-accuracy",
      "tileshade math-accuracy",
      "Measures the kernel's own math (master_shader/kernel_math.h) against double-precision libm:\n"
      "max error in ULPs of the float result, max relative error, and ns per call (16 lanes at a\n"
      "time on one core, best of 7). Exhaustive over every float of the stated range, which covers\n"
      "the inputs the kernel uses; pow is sampled (two arguments). ts_rsqrt_nonneg is the shipping\n"
      "sqrt then divide; the Newton rows the bit-trick estimate with 3 (shipping until\n"
      "docs/performance.md section 10), 2 and 1 steps (error-report's tiers); the 'fast' rows the degree-5\n"
      "exp2/log2 tier (TS_MATH_FAST_EXP_LOG, measured for speed and image error by error-report); the\n"
      "'pre-s18' rows the exp2 and log2 that shipped until docs/performance.md section 18 (TS_MATH_PREV_EXP_LOG).",
      {},
      0,
      0};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  struct Row {
    const char* name;
    const char* range;
    uint32_t lo, hi;
    std::function<vf(vf)> f;
    double (*want)(double);
    double rel_floor;
    float time_lo, time_hi;
  };
  const std::vector<Row> rows = {
      {"ts_exp2", "[-126, -2^-20] every float", bitsOf(-std::ldexp(1.0f, -20)), bitsOf(-126.0f), ts_exp2, exp2d, 0, -30, 0},
      {"ts_exp2", "[2^-20, 127] every float", bitsOf(std::ldexp(1.0f, -20)), bitsOf(127.0f), ts_exp2, exp2d, 0, 0, 30},
      {"ts_log2", "[2^-126, 1] every float (N.H)", bitsOf(std::ldexp(1.0f, -126)), bitsOf(1.0f), ts_log2, log2d, 1e-30, 0.01f, 1},
      {"ts_log2", "(1, 2^24] every float", bitsOf(1.0f) + 1, bitsOf(16777216.0f), ts_log2, log2d, 1e-30, 1, 1000},
      {"ts_rsqrt_nonneg", "[1, 4) every float (= all normals)", bitsOf(1.0f), bitsOf(4.0f) - 1, ts_rsqrt_nonneg, rsqrtd, 0, 0.01f, 100},
      {"rsqrt 3 Newton steps", "[1, 4) every float", bitsOf(1.0f), bitsOf(4.0f) - 1, [](vf x) { return ts_rsqrt_nonneg_steps(x, 3); }, rsqrtd, 0, 0.01f, 100},
      {"rsqrt 2 Newton steps", "[1, 4) every float", bitsOf(1.0f), bitsOf(4.0f) - 1, [](vf x) { return ts_rsqrt_nonneg_steps(x, 2); }, rsqrtd, 0, 0.01f, 100},
      {"rsqrt 1 Newton step", "[1, 4) every float", bitsOf(1.0f), bitsOf(4.0f) - 1, [](vf x) { return ts_rsqrt_nonneg_steps(x, 1); }, rsqrtd, 0, 0.01f, 100},
      {"exp2 deg-7 (pre-s18)", "[-126, -2^-20] every float", bitsOf(-std::ldexp(1.0f, -20)), bitsOf(-126.0f), ts_exp2_in_range_deg7, exp2d, 0, -30, 0},
      {"log2 deg-9 (pre-s18)", "[2^-126, 1] every float (N.H)", bitsOf(std::ldexp(1.0f, -126)), bitsOf(1.0f), ts_log2_normal_deg9, log2d, 1e-30, 0.01f, 1},
      {"log2 deg-9 (pre-s18)", "(1, 2^24] every float", bitsOf(1.0f) + 1, bitsOf(16777216.0f), ts_log2_normal_deg9, log2d, 1e-30, 1, 1000},
      {"exp2 fast (deg 5)", "[-126, -2^-20] every float", bitsOf(-std::ldexp(1.0f, -20)), bitsOf(-126.0f), ts_exp2_in_range_deg5, exp2d, 0, -30, 0},
      {"exp2 fast (deg 5)", "[2^-20, 127] every float", bitsOf(std::ldexp(1.0f, -20)), bitsOf(127.0f), ts_exp2_in_range_deg5, exp2d, 0, 0, 30},
      {"log2 fast (deg 5)", "[2^-126, 1] every float (N.H)", bitsOf(std::ldexp(1.0f, -126)), bitsOf(1.0f), ts_log2_normal_deg5, log2d, 1e-30, 0.01f, 1},
      {"log2 fast (deg 5)", "(1, 2^24] every float", bitsOf(1.0f) + 1, bitsOf(16777216.0f), ts_log2_normal_deg5, log2d, 1e-30, 1, 1000},
  };
  std::printf("%-22s %-36s %14s %10s %12s %14s %8s\n", "function", "input range", "floats", "max ULP", "max rel",
              "worst x", "ns/call");
  for (const Row& r : rows) {
    const uint32_t lo = std::min(r.lo, r.hi), hi = std::max(r.lo, r.hi);
    const Accuracy a = exhaustive(lo, hi, r.f, r.want, r.rel_floor);
    std::printf("%-22s %-36s %14llu %10.2f %12.3e %14.7g %8.3f\n", r.name, r.range, (unsigned long long)a.count,
                a.max_ulp, a.max_rel, a.worst_x, nsPerCall(r.f, r.time_lo, r.time_hi));
    std::fflush(stdout);
  }
  // pow on the specular domain: x in (0, 1], n in [2, 2048]; sampled, results >= 2^-24 only.
  enum PowForm { kShipping, kPrev, kFast };
  struct PowRow {
    float n;
    PowForm form;
  };
  for (const PowRow pr : {PowRow{2, kShipping}, PowRow{16, kShipping}, PowRow{128, kShipping}, PowRow{1024, kShipping},
                          PowRow{2048, kShipping}, PowRow{16, kPrev}, PowRow{2048, kPrev}, PowRow{16, kFast},
                          PowRow{2048, kFast}}) {
    const float n = pr.n;
    const auto pow_f = [pr](vf x, vf y) {
      return pr.form == kFast ? ts_pow_unit_fast(x, y) : pr.form == kPrev ? ts_pow_unit_prev(x, y) : ts_pow_unit(x, y);
    };
    Accuracy a;
    for (uint32_t b = bitsOf(std::ldexp(1.0f, -24)); b <= bitsOf(1.0f); b += 7) {
      const float x = floatOf(b);
      const double w = std::pow(double(x), double(n));
      if (w < std::ldexp(1.0, -24)) continue;
      const double got = pow_f(vsplat(x), vsplat(n))[0];
      const double d = std::fabs(got - w);
      if (d / ulpAt(w) > a.max_ulp) {
        a.max_ulp = d / ulpAt(w);
        a.worst_x = x;
      }
      a.max_rel = std::max(a.max_rel, d / w);
      ++a.count;
    }
    char name[64], range[64];
    std::snprintf(name, sizeof name, pr.form == kFast ? "pow fast n=%g" : pr.form == kPrev ? "pow pre-s18 n=%g" : "ts_pow_unit n=%g",
                  double(n));
    std::snprintf(range, sizeof range, "(0, 1], every 7th float, x^n >= 2^-24");
    std::printf("%-22s %-36s %14llu %10.2f %12.3e %14.7g %8.3f\n", name, range, (unsigned long long)a.count, a.max_ulp,
                a.max_rel, a.worst_x, nsPerCall([&pow_f, n](vf x) { return pow_f(x, vsplat(n)); }, 0.5f, 1.0f));
    std::fflush(stdout);
  }
  std::printf("\nULP: |kernel - double| in units of the last place of the float nearest the double result.\n"
              "max rel: over results >= the row's floor. ns/call: per lane, 16 lanes per call, one core.\n");
  return 0;
}

}  // namespace tileshade::cli
