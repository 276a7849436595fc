// tests/test_image_compare.cpp — the compare metrics on images with known differences.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "scene/image_compare.h"

using namespace tileshade;

static FloatImage uniformImage(int w, int h, float v) {
  FloatImage img;
  img.width = w;
  img.height = h;
  img.rgba.assign(size_t(w) * h * 4, v);
  for (size_t p = 0; p < size_t(w) * h; ++p) img.rgba[p * 4 + 3] = 1.0f;
  return img;
}

TEST_CASE("compare reports zero error and infinite PSNR for identical images", "[compare]") {
  const FloatImage a = uniformImage(8, 4, 0.5f);
  CompareResult r;
  std::string err;
  REQUIRE(compareImages(a, a, &r, &err));
  CHECK(r.max_abs == 0.0);
  CHECK(r.max_rel == 0.0);
  CHECK(r.differing_pixels == 0);
  CHECK(std::isinf(r.psnr_db));
  CHECK(r.pixels_above_floor == 32);
}

TEST_CASE("compare measures a single 10 percent change exactly", "[compare]") {
  const FloatImage a = uniformImage(10, 10, 0.5f);
  FloatImage b = a;
  b.rgba[4 * 37 + 0] = 0.55f;  // R of pixel 37: +10% of 0.5
  CompareResult r;
  std::string err;
  REQUIRE(compareImages(a, b, &r, &err));
  CHECK(r.differing_pixels == 1);
  CHECK(r.max_abs == Approx(0.05).epsilon(1e-6));
  CHECK(r.max_rel == Approx(0.1).epsilon(1e-5));
  CHECK(r.mean_rel == Approx(0.1 / 100).epsilon(1e-5));
  CHECK(r.p99_rel == 0.0);  // 99 of 100 pixels are exact
}

TEST_CASE("compare p99 is the nearest-rank 99th percentile of per-pixel errors", "[compare]") {
  FloatImage a = uniformImage(100, 1, 1.0f);
  FloatImage b = a;
  for (int i = 0; i < 100; ++i) b.rgba[size_t(i) * 4] = 1.0f + 0.01f * float(i + 1);
  CompareResult r;
  std::string err;
  REQUIRE(compareImages(a, b, &r, &err));
  CHECK(r.p99_rel == Approx(0.99).epsilon(1e-5));
  CHECK(r.max_rel == Approx(1.00).epsilon(1e-5));
  CHECK(r.mean_rel == Approx(0.505).epsilon(1e-5));
}

TEST_CASE("compare ignores pixels below the floor for relative error", "[compare]") {
  FloatImage a = uniformImage(2, 1, 1.0f);
  a.rgba[4 + 0] = a.rgba[4 + 1] = a.rgba[4 + 2] = 1e-4f;  // pixel 1 is below the floor
  FloatImage b = a;
  b.rgba[4 + 0] = 2e-4f;  // +100% relative, but below the floor
  CompareResult r;
  std::string err;
  REQUIRE(compareImages(a, b, &r, &err));
  CHECK(r.pixels_above_floor == 1);
  CHECK(r.max_rel == 0.0);
  CHECK(r.differing_pixels == 1);
  CHECK(r.max_abs == Approx(1e-4).epsilon(1e-3));
}

TEST_CASE("compare counts NaN and Inf values of each file", "[compare]") {
  const FloatImage a = uniformImage(4, 4, 0.25f);
  FloatImage b = a;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  b.rgba[0] = nan;
  b.rgba[5] = nan;
  b.rgba[10] = nan;
  b.rgba[12] = inf;
  b.rgba[17] = -inf;
  CompareResult r;
  std::string err;
  REQUIRE(compareImages(a, b, &r, &err));
  CHECK(r.nan_a == 0);
  CHECK(r.inf_a == 0);
  CHECK(r.nan_b == 3);
  CHECK(r.inf_b == 2);
  CHECK(std::isinf(r.max_rel));  // a NaN where the reference is finite is an unbounded error
}

TEST_CASE("compare PSNR matches the documented tonemap on a uniform difference", "[compare]") {
  // Choose x so that the tonemapped value is exactly 0.1 against a black reference: MSE = 0.01.
  const double linear = std::pow((0.1 + 0.055) / 1.055, 2.4);  // sRGB decode of 0.1
  const double x = linear / (1.0 - linear);                      // inverse of x / (1 + x)
  const FloatImage a = uniformImage(16, 16, 0.0f);
  const FloatImage b = uniformImage(16, 16, float(x));
  CompareResult r;
  std::string err;
  REQUIRE(compareImages(a, b, &r, &err));
  CHECK(r.psnr_db == Approx(20.0).epsilon(1e-4));
}

TEST_CASE("compare refuses images of different sizes", "[compare]") {
  const FloatImage a = uniformImage(4, 4, 0.0f);
  const FloatImage b = uniformImage(4, 5, 0.0f);
  CompareResult r;
  std::string err;
  CHECK_FALSE(compareImages(a, b, &r, &err));
  CHECK(err.find("differ in size") != std::string::npos);
}
