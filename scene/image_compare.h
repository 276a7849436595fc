// scene/image_compare.h — error metrics between a reference and a test image (tileshade compare).
#pragma once
#include <cstdint>
#include <string>

#include "scene/hdr_image.h"

namespace tileshade {

/// Relative errors are taken only over pixels whose reference max(R,G,B) is at least this floor,
/// per channel as |t - r| / max(|r|, floor). Documented in docs/formats.md ("compare").
constexpr double kCompareFloor = 1.0e-3;

struct CompareResult {
  int width = 0, height = 0;
  double max_abs = 0;         ///< over all pixels and RGB channels (finite values only)
  double max_rel = 0;         ///< over pixels above the floor
  double mean_rel = 0;
  double p99_rel = 0;
  int64_t pixels_above_floor = 0;
  double psnr_db = 0;         ///< after the fixed tonemap; +inf when identical
  int64_t differing_pixels = 0;  ///< any of R, G, B, A differs (bitwise, NaN == NaN)
  int64_t nan_a = 0, inf_a = 0, nan_b = 0, inf_b = 0;  ///< channel-value counts per file
};

/// Fixed tonemap used for PSNR: per channel x -> x / (1 + x) (Reinhard, exposure 1), sanitised
/// (NaN -> 0, +Inf -> 1), then sRGB-encoded; PSNR with MAX = 1 over R, G, B.
double tonemapForPsnr(float linear);

/// Compares two images of equal size. Returns false (with *err) when the sizes differ.
bool compareImages(const FloatImage& reference, const FloatImage& test, CompareResult* out,
                   std::string* err);

std::string compareResultToText(const CompareResult& r);
std::string compareResultToJson(const CompareResult& r);

}  // namespace tileshade
