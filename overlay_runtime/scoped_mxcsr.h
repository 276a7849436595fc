// overlay_runtime/scoped_mxcsr.h — sets the calling thread's SSE control and status register (MXCSR) for a scope.
#pragma once
#include <immintrin.h>

namespace tileshade {

/// An MXCSR on the calling thread while it lives; the thread's own mode (and flags) after.
struct ScopedMxcsr {
  const unsigned saved = _mm_getcsr();
  explicit ScopedMxcsr(unsigned mode) { _mm_setcsr(mode); }
  ~ScopedMxcsr() { _mm_setcsr(saved); }
  ScopedMxcsr(const ScopedMxcsr&) = delete;
  ScopedMxcsr& operator=(const ScopedMxcsr&) = delete;
};

/// MXCSR bits: round toward zero (rounding control), and flush-to-zero with denormals-are-zero.
inline constexpr unsigned kMxcsrRoundTowardZero = 0x6000u;
inline constexpr unsigned kMxcsrFlushDenormals = 0x8040u;

}  // namespace tileshade
