// cli/bench_machine_moment.cpp — the FP and memory state of the machine, measured briefly (see
// bench_machine_moment.h).
#include "cli/bench_machine_moment.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "cli/bench_feature_cost.h"

namespace tileshade::cli {

double copyGigabytesPerSecond() {
  constexpr size_t kBytes = size_t(64) << 20;  // twice this VM's L3: the copy reaches memory
  std::vector<unsigned char> a(kBytes, 1), b(kBytes, 2);
  double best = 1e30;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), kBytes);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    a[size_t(rep) * 4096] = b[kBytes - 1 - size_t(rep)];  // each copy depends on the one before
  }
  return double(kBytes) / best / 1e9;
}

void printMachineMoment(const char* when) {
  std::printf("machine at the %s: the light loop takes %.1f cycles per shaded diffuse light-quad (about 16 when\n"
              "this VM's FP pipes are not shared, 25 when they are), a 64 MiB copy runs at %.1f GB/s\n"
              "(docs/performance.md section 1)\n",
              when, diffuseLightQuadCycles(), copyGigabytesPerSecond());
}

}  // namespace tileshade::cli
