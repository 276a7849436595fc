// overlay_runtime/elapsed_ns.h — the runtime's clock and the nanoseconds elapsed since a time point
// (phase timers of render_stats.def, overlay load times).
#pragma once
#include <chrono>
#include <cstdint>

namespace tileshade {

using Clock = std::chrono::steady_clock;

inline uint64_t nsSince(Clock::time_point t0) {
  return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
}

}  // namespace tileshade
