// cli/bench_divider_floor.cpp — the kernel's divider work per light-quad, alone (see
// bench_divider_floor.h): eight chains so that the divider, not a chain's latency, binds.
#include "cli/bench_divider_floor.h"

#include <algorithm>
#include <chrono>

namespace tileshade::cli {

namespace {

typedef float v16f __attribute__((vector_size(64)));
constexpr int kChains = 8;
constexpr long kIterations = 20000;

// One light-quad per chain and iteration: the attenuation's division and 1/|lv| as the kernel
// computes them (docs/shading.md), fed back so nothing leaves the loop; the values stay in
// [1, 2] (0.25 (att + inv_d) + 1 for d2 in [1, 2]), away from denormals and infinities.
#define TS_DIVIDER_LOOP_BODY                                                               \
  for (long i = 0; i < kIterations; ++i) {                                                 \
    for (int k = 0; k < kChains; ++k) {                                                    \
      const v16f d2 = x[k];                                                                \
      const v16f att = one / (bias + d2);                                                  \
      const v16f inv_d = one / __builtin_elementwise_sqrt(d2);                             \
      x[k] = (att + inv_d) * quarter + one;                                                \
    }                                                                                      \
    __asm__ volatile("" : : "r"(x) : "memory");                                            \
  }

__attribute__((target("avx512f,avx512vl"), noinline)) void loopAvx512(v16f* x) {
  const v16f one = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}, bias = one * 0.01f, quarter = one * 0.25f;
  TS_DIVIDER_LOOP_BODY
}

__attribute__((target("avx2,fma"), noinline)) void loopAvx2(v16f* x) {
  const v16f one = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1}, bias = one * 0.01f, quarter = one * 0.25f;
  TS_DIVIDER_LOOP_BODY
}
#undef TS_DIVIDER_LOOP_BODY

}  // namespace

double dividerFloorNsPerLightQuad(KernelIsa isa) {
  alignas(64) v16f x[kChains];
  double best = 1e30;
  for (int rep = 0; rep < 30; ++rep) {  // short runs, best of many: a shared core preempts long ones
    for (int k = 0; k < kChains; ++k)
      for (int j = 0; j < 16; ++j) x[k][j] = 1.0f + 0.01f * float(k * 16 + j);
    const auto t0 = std::chrono::steady_clock::now();
    switch (isa) {  // no default: a new row of kernel_isas.def needs its loop here (-Wswitch)
      case KernelIsa::Avx512: loopAvx512(x); break;
      case KernelIsa::Avx2: loopAvx2(x); break;
    }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, ns / double(kIterations * kChains));
  }
  return best;
}

}  // namespace tileshade::cli
