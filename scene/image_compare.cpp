// scene/image_compare.cpp — error metrics between a reference and a test image.
#include "scene/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

namespace tileshade {

static double srgbEncode(double c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

double tonemapForPsnr(float linear) {
  double x = linear;
  if (std::isnan(x) || x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return srgbEncode(x / (1.0 + x));
}

static void countNonFinite(const FloatImage& img, int64_t* nan, int64_t* inf) {
  *nan = 0;
  *inf = 0;
  for (float v : img.rgba) {
    if (std::isnan(v)) ++*nan;
    else if (std::isinf(v)) ++*inf;
  }
}

static bool sameBits(float a, float b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  uint32_t ua, ub;
  std::memcpy(&ua, &a, 4);
  std::memcpy(&ub, &b, 4);
  return ua == ub;
}

bool compareImages(const FloatImage& ref, const FloatImage& test, CompareResult* out,
                   std::string* err) {
  if (ref.width != test.width || ref.height != test.height) {
    *err = "images differ in size: " + std::to_string(ref.width) + "x" + std::to_string(ref.height) +
           " vs " + std::to_string(test.width) + "x" + std::to_string(test.height);
    return false;
  }
  CompareResult r;
  r.width = ref.width;
  r.height = ref.height;
  countNonFinite(ref, &r.nan_a, &r.inf_a);
  countNonFinite(test, &r.nan_b, &r.inf_b);

  const size_t pixels = size_t(ref.width) * size_t(ref.height);
  std::vector<double> rel;
  rel.reserve(pixels);
  double sq_sum = 0.0;
  for (size_t p = 0; p < pixels; ++p) {
    const float* a = &ref.rgba[p * 4];
    const float* b = &test.rgba[p * 4];
    bool differs = false;
    for (int c = 0; c < 4; ++c) differs |= !sameBits(a[c], b[c]);
    if (differs) ++r.differing_pixels;

    bool ref_finite = true, test_finite = true;
    double ref_max = 0.0;
    for (int c = 0; c < 3; ++c) {
      ref_finite &= std::isfinite(a[c]);
      test_finite &= std::isfinite(b[c]);
      if (std::isfinite(a[c])) ref_max = std::max(ref_max, std::fabs(double(a[c])));
      if (std::isfinite(a[c]) && std::isfinite(b[c]))
        r.max_abs = std::max(r.max_abs, std::fabs(double(b[c]) - double(a[c])));
      const double ta = tonemapForPsnr(a[c]) - tonemapForPsnr(b[c]);
      sq_sum += ta * ta;
    }
    if (ref_finite && ref_max >= kCompareFloor) {
      double pixel_rel = 0.0;
      if (!test_finite) {
        // A NaN or Inf where the reference is finite is an unbounded error.
        pixel_rel = std::numeric_limits<double>::infinity();
      } else {
        for (int c = 0; c < 3; ++c) {
          const double denom = std::max(std::fabs(double(a[c])), kCompareFloor);
          pixel_rel = std::max(pixel_rel, std::fabs(double(b[c]) - double(a[c])) / denom);
        }
      }
      rel.push_back(pixel_rel);
    }
  }
  r.pixels_above_floor = int64_t(rel.size());
  if (!rel.empty()) {
    double sum = 0.0;
    for (double e : rel) {
      r.max_rel = std::max(r.max_rel, e);
      sum += e;
    }
    r.mean_rel = sum / double(rel.size());
    // p99: the smallest error that at least 99% of the pixels do not exceed (nearest rank).
    const size_t rank = size_t(std::ceil(0.99 * double(rel.size())));
    const size_t k = std::min(rel.size() - 1, rank == 0 ? 0 : rank - 1);
    std::nth_element(rel.begin(), rel.begin() + std::ptrdiff_t(k), rel.end());
    r.p99_rel = rel[k];
  }
  const double mse = pixels ? sq_sum / double(pixels * 3) : 0.0;
  r.psnr_db = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  *out = r;
  return true;
}

std::string compareResultToText(const CompareResult& r) {
  std::ostringstream o;
  o.precision(6);
  o << "size             " << r.width << "x" << r.height << "\n"
    << "max abs          " << r.max_abs << "\n"
    << "max rel          " << r.max_rel << "\n"
    << "mean rel         " << r.mean_rel << "\n"
    << "p99 rel          " << r.p99_rel << "\n"
    << "pixels >= floor  " << r.pixels_above_floor << " (floor " << kCompareFloor << ")\n"
    << "psnr             " << (std::isinf(r.psnr_db) ? std::string("inf") : std::to_string(r.psnr_db))
    << " dB (tonemap x/(1+x), sRGB, MAX 1)\n"
    << "differing pixels " << r.differing_pixels << "\n"
    << "nan/inf A        " << r.nan_a << " / " << r.inf_a << "\n"
    << "nan/inf B        " << r.nan_b << " / " << r.inf_b << "\n";
  return o.str();
}

static nlohmann::json finiteOrString(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return v;
}

std::string compareResultToJson(const CompareResult& r) {
  nlohmann::json j;
  j["width"] = r.width;
  j["height"] = r.height;
  j["max_abs"] = finiteOrString(r.max_abs);
  j["max_rel"] = finiteOrString(r.max_rel);
  j["mean_rel"] = finiteOrString(r.mean_rel);
  j["p99_rel"] = finiteOrString(r.p99_rel);
  j["pixels_above_floor"] = r.pixels_above_floor;
  j["floor"] = kCompareFloor;
  j["psnr_db"] = finiteOrString(r.psnr_db);
  j["differing_pixels"] = r.differing_pixels;
  j["nan_a"] = r.nan_a;
  j["inf_a"] = r.inf_a;
  j["nan_b"] = r.nan_b;
  j["inf_b"] = r.inf_b;
  return j.dump(2) + "\n";
}

}  // namespace tileshade
