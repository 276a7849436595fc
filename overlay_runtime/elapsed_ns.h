// overlay_runtime/elapsed_ns.h — the runtime's clock and the nanoseconds elapsed since a time point
// (phase timers of render_stats.def, overlay load times).
#pragma once
#include <chrono>
#include <cstdint>

namespace tileshade {

using Clock = std::chrono::steady_clock;

inline uint64_t nsBetween(Clock::time_point t0, Clock::time_point t1) {
  return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
}

inline uint64_t nsSince(Clock::time_point t0) { return nsBetween(t0, Clock::now()); }

}  // namespace tileshade
