// tests/test_flip.cpp — FLIP (scene/flip.h) on images with known answers: zero, bounds, symmetry, a hand-derived flat-field value, ordering, HDR exposures.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "scene/flip.h"

using namespace tileshade;

namespace {

RgbPlanes flatPlanes(int w, int h, float r, float g, float b) {
  RgbPlanes p;
  p.width = w;
  p.height = h;
  p.r.assign(size_t(w) * size_t(h), r);
  p.g.assign(size_t(w) * size_t(h), g);
  p.b.assign(size_t(w) * size_t(h), b);
  return p;
}

RgbPlanes noisePlanes(int w, int h, unsigned seed) {
  RgbPlanes p = flatPlanes(w, h, 0, 0, 0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (size_t i = 0; i < p.r.size(); ++i) {
    p.r[i] = u(rng);
    p.g[i] = u(rng);
    p.b[i] = u(rng);
  }
  return p;
}

FloatImage hdrNoise(int w, int h, unsigned seed, float scale) {
  FloatImage img;
  img.width = w;
  img.height = h;
  std::mt19937 rng(seed);
  std::exponential_distribution<float> e(1.0f);
  for (int i = 0; i < w * h; ++i) {
    for (int c = 0; c < 3; ++c) img.rgba.push_back(scale * e(rng));
    img.rgba.push_back(1.0f);
  }
  return img;
}

// The colour pipeline written out here from the paper's formulas (section 4.1), independently of
// scene/flip_color.cpp: sRGB -> linear -> XYZ (D65) -> CIELab -> Hunt -> HyAB -> ^0.7 -> remap.
struct Lab {
  double L, a, b;
};
Lab huntLabOfLinear(double r, double g, double b) {
  const double X = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  const double Y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double Z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  const double Xn = 0.4124564 + 0.3575761 + 0.1804375, Yn = 0.2126729 + 0.7151522 + 0.0721750,
               Zn = 0.0193339 + 0.1191920 + 0.9503041;
  auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : t * 841.0 / 108.0 + 4.0 / 29.0; };
  const double L = 116.0 * f(Y / Yn) - 16.0;
  const double a = 500.0 * (f(X / Xn) - f(Y / Yn)), bb = 200.0 * (f(Y / Yn) - f(Z / Zn));
  return {L, 0.01 * L * a, 0.01 * L * bb};
}
double decodeSrgb(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double hyabOf(Lab x, Lab y) { return std::fabs(x.L - y.L) + std::sqrt((x.a - y.a) * (x.a - y.a) + (x.b - y.b) * (x.b - y.b)); }
double handFlipFlat(double r0, double g0, double b0, double r1, double g1, double b1) {
  const Lab x = huntLabOfLinear(decodeSrgb(r0), decodeSrgb(g0), decodeSrgb(b0));
  const Lab y = huntLabOfLinear(decodeSrgb(r1), decodeSrgb(g1), decodeSrgb(b1));
  const double cmax = std::pow(hyabOf(huntLabOfLinear(0, 1, 0), huntLabOfLinear(0, 0, 1)), 0.7);
  const double e = std::pow(hyabOf(x, y), 0.7);
  return e < 0.4 * cmax ? 0.95 * e / (0.4 * cmax) : 0.95 + 0.05 * (e - 0.4 * cmax) / (0.6 * cmax);
}

}  // namespace

TEST_CASE("FLIP of identical images is 0 at every pixel (LDR and HDR)", "[flip]") {
  const RgbPlanes a = noisePlanes(40, 30, 1);
  FlipMap m;
  std::string err;
  REQUIRE(ldrFlip(a, a, flipDefaultPixelsPerDegree(), &m, &err));
  REQUIRE(m.error.size() == 1200);
  for (float e : m.error) REQUIRE(e == 0.0f);
  const FloatImage h = hdrNoise(40, 30, 2, 3.0f);
  REQUIRE(hdrFlip(h, h, flipDefaultPixelsPerDegree(), &m, nullptr, &err));
  for (float e : m.error) REQUIRE(e == 0.0f);
}

TEST_CASE("FLIP stays in [0, 1] on unrelated noise and on black against white", "[flip]") {
  FlipMap m;
  std::string err;
  REQUIRE(ldrFlip(noisePlanes(48, 32, 3), noisePlanes(48, 32, 4), flipDefaultPixelsPerDegree(), &m, &err));
  double mx = 0;
  for (float e : m.error) {
    REQUIRE(e >= 0.0f);
    REQUIRE(e <= 1.0f);
    mx = std::max(mx, double(e));
  }
  CHECK(mx > 0.5);  // unrelated noise is very visible
  REQUIRE(ldrFlip(flatPlanes(16, 16, 0, 0, 0), flatPlanes(16, 16, 1, 1, 1), flipDefaultPixelsPerDegree(), &m, &err));
  for (float e : m.error) REQUIRE(e == Approx(handFlipFlat(0, 0, 0, 1, 1, 1)).epsilon(1e-4));
  CHECK(m.error[0] <= 1.0f);
}

TEST_CASE("LDR-FLIP is symmetric: swapping reference and test gives the same map", "[flip]") {
  const RgbPlanes a = noisePlanes(37, 23, 5), b = noisePlanes(37, 23, 6);
  FlipMap ab, ba;
  std::string err;
  REQUIRE(ldrFlip(a, b, flipDefaultPixelsPerDegree(), &ab, &err));
  REQUIRE(ldrFlip(b, a, flipDefaultPixelsPerDegree(), &ba, &err));
  REQUIRE(ab.error == ba.error);
}

TEST_CASE("FLIP of a pure colour change on a flat field equals the colour pipeline derived by hand", "[flip]") {
  // Flat fields: the CSF filters (normalised) leave them unchanged and both feature detectors
  // (zero-sum kernels) give 0, so FLIP is the colour term alone.
  struct Case {
    double r0, g0, b0, r1, g1, b1;
  };
  for (const Case c : {Case{0.5, 0.5, 0.5, 0.5, 0.4, 0.3}, Case{0.2, 0.6, 0.3, 0.25, 0.6, 0.3},
                       Case{0.9, 0.1, 0.1, 0.1, 0.1, 0.9}, Case{0.5, 0.5, 0.5, 0.51, 0.51, 0.51}}) {
    FlipMap m;
    std::string err;
    REQUIRE(ldrFlip(flatPlanes(24, 20, float(c.r0), float(c.g0), float(c.b0)),
                    flatPlanes(24, 20, float(c.r1), float(c.g1), float(c.b1)), flipDefaultPixelsPerDegree(), &m, &err));
    const double expected = handFlipFlat(float(c.r0), float(c.g0), float(c.b0), float(c.r1), float(c.g1), float(c.b1));
    INFO("case " << c.r0 << "," << c.g0 << "," << c.b0 << " -> " << c.r1 << "," << c.g1 << "," << c.b1);
    for (float e : m.error) REQUIRE(e == Approx(expected).epsilon(2e-4));
  }
}

TEST_CASE("FLIP grows with the size of the difference", "[flip]") {
  double previous = 0;
  for (float d : {0.01f, 0.03f, 0.1f, 0.3f}) {
    FlipMap m;
    std::string err;
    RgbPlanes test = noisePlanes(32, 32, 7);
    const RgbPlanes ref = test;
    for (float& v : test.g) v = std::min(1.0f, v + d);
    REQUIRE(ldrFlip(ref, test, flipDefaultPixelsPerDegree(), &m, &err));
    INFO("green + " << d);
    CHECK(m.mean() > previous);
    previous = m.mean();
  }
}

TEST_CASE("FLIP sees a removed edge more than the same pixels' colour change on a flat field", "[flip]") {
  // Reference: a vertical black/white step; test: all white. Pixels right beside the step differ
  // in colour only slightly after filtering, but the feature term raises their error.
  RgbPlanes ref = flatPlanes(40, 8, 1, 1, 1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 20; ++x) ref.r[size_t(y * 40 + x)] = ref.g[size_t(y * 40 + x)] = ref.b[size_t(y * 40 + x)] = 0;
  const RgbPlanes test = flatPlanes(40, 8, 1, 1, 1);
  FlipMap m;
  std::string err;
  REQUIRE(ldrFlip(ref, test, flipDefaultPixelsPerDegree(), &m, &err));
  // Far from the step on the white side the images agree: 0; on the black side: the flat value.
  CHECK(m.error[size_t(4 * 40 + 39)] == Approx(0.0).margin(1e-6));
  CHECK(m.error[size_t(4 * 40 + 0)] == Approx(handFlipFlat(0, 0, 0, 1, 1, 1)).epsilon(1e-4));
  // Just right of the step, the white side: the colour difference is small but the edge is gone.
  CHECK(m.error[size_t(4 * 40 + 21)] > 0.3);
}

TEST_CASE("HDR-FLIP exposure range of a flat image maps its luminance to 0.85 through ACES", "[flip]") {
  FloatImage flat;
  flat.width = 8;
  flat.height = 8;
  for (int i = 0; i < 64; ++i) flat.rgba.insert(flat.rgba.end(), {2.0f, 2.0f, 2.0f, 1.0f});
  // Solve ACES(x) = 0.85 by bisection: (0.9036 x^2 + 0.018 x) / (0.8748 x^2 + 0.354 x + 0.14).
  double lo = 0, hi = 100;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 * (lo + hi);
    const double t = (0.6 * 0.6 * 2.51 * x * x + 0.6 * 0.03 * x) / (0.6 * 0.6 * 2.43 * x * x + 0.6 * 0.59 * x + 0.14);
    (t < 0.85 ? lo : hi) = x;
  }
  const FlipExposures e = hdrFlipExposures(flat);
  CHECK(e.start == Approx(std::log2(lo / 2.0)).epsilon(1e-9));
  CHECK(e.stop == Approx(e.start).epsilon(1e-12));
  CHECK(e.count == 2);
}

TEST_CASE("HDR-FLIP of a brightened image lies in [0, 1] over a real exposure range, and its cached reference gives the same map", "[flip]") {
  const FloatImage ref = hdrNoise(24, 24, 8, 2.0f);
  FloatImage test = ref;
  for (size_t i = 0; i < test.rgba.size(); i += 4) test.rgba[i] *= 1.2f;
  FlipMap hdr, hdr2;
  FlipExposures ex;
  std::string err;
  REQUIRE(hdrFlip(ref, test, flipDefaultPixelsPerDegree(), &hdr, &ex, &err));
  REQUIRE(ex.count >= 2);
  CHECK(ex.stop > ex.start);
  for (float v : hdr.error) REQUIRE((v >= 0.0f && v <= 1.0f));
  CHECK(hdr.mean() > 0.0);
  // The reference cache gives the same map as the one-shot function.
  const HdrFlipReference cached(ref, flipDefaultPixelsPerDegree());
  REQUIRE(cached.evaluate(test, &hdr2, &err));
  CHECK(hdr.error == hdr2.error);
}

TEST_CASE("FLIP refuses images of different sizes with a message naming both", "[flip]") {
  FlipMap m;
  std::string err;
  CHECK_FALSE(ldrFlip(flatPlanes(4, 4, 0, 0, 0), flatPlanes(5, 4, 0, 0, 0), 67.0, &m, &err));
  CHECK(err.find("4x4 vs 5x4") != std::string::npos);
}
