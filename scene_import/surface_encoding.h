// scene_import/surface_encoding.h — unorm8 and linear-to-sRGB8 byte encoding of G-buffer fields.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tileshade::import {

inline uint32_t unorm8(double x) {
  if (!(x > 0.0)) return 0;  // NaN and negatives -> 0
  return uint32_t(std::nearbyint(std::min(x, 1.0) * 255.0));
}

/// Linear -> sRGB code: the largest code whose decision threshold (the linear value halfway, in
/// sRGB, to the code below) is <= c, so the result is the correctly rounded sRGB encoding.
inline uint32_t srgb8(double c) {
  struct Table {
    double threshold[256];
    Table() {
      threshold[0] = -1.0;
      for (int b = 1; b < 256; ++b) {
        const double e = (b - 0.5) / 255.0;
        threshold[b] = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
      }
    }
  };
  static const Table table;
  if (!(c >= 0.0)) return 0;
  uint32_t lo = 0, hi = 255;
  while (lo < hi) {
    const uint32_t mid = (lo + hi + 1) / 2;
    if (table.threshold[mid] <= c) lo = mid; else hi = mid - 1;
  }
  return lo;
}

}  // namespace tileshade::import
