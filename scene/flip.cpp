// scene/flip.cpp — LDR-FLIP and HDR-FLIP (Andersson et al., HPG 2020; Eurographics 2021): CSF filtering in
// YCxCz, Hunt-adjusted CIELab HyAB colour error, edge/point feature error, HDR exposure range and maximum.
#include "scene/flip.h"

#include <algorithm>
#include <atomic>
#include <functional>
#include <thread>
#include <cmath>
#include <limits>
#include <numbers>

#include "scene/flip_color.h"
#include "scene/flip_internal.h"
#include "scene/image_compare.h"
#include "scene/worker_count.h"

namespace tileshade {

using flip::Vec3;

double flipDefaultPixelsPerDegree() { return 0.7 * (3840.0 / 0.7) * std::numbers::pi / 180.0; }

double FlipMap::mean() const {
  double s = 0;
  for (float e : error) s += e;
  return error.empty() ? 0.0 : s / double(error.size());
}

double FlipMap::quantile(double q) const {
  if (error.empty()) return 0.0;
  std::vector<float> v = error;
  const size_t k = std::min(v.size() - 1, size_t(std::clamp(q, 0.0, 1.0) * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

namespace flip {

namespace {

using Plane = std::vector<float>;

// Separable convolution with clamp-to-edge borders: rows with kx, then columns with ky.
Plane convolveSeparable(const Plane& in, int w, int h, const std::vector<double>& kx, const std::vector<double>& ky) {
  const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
  Plane tmp(in.size()), out(in.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int i = -rx; i <= rx; ++i) s += kx[size_t(i + rx)] * in[size_t(y) * size_t(w) + size_t(std::clamp(x + i, 0, w - 1))];
      tmp[size_t(y) * size_t(w) + size_t(x)] = float(s);
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int i = -ry; i <= ry; ++i) s += ky[size_t(i + ry)] * tmp[size_t(std::clamp(y + i, 0, h - 1)) * size_t(w) + size_t(x)];
      out[size_t(y) * size_t(w) + size_t(x)] = float(s);
    }
  return out;
}

// The contrast sensitivity filter of one YCxCz channel (paper section 4.1, table 1): a sum of up
// to two Gaussians a_k sqrt(pi / b_k) exp(-pi^2 r^2 / b_k), r in degrees, normalised to sum 1 over
// the (2R+1)^2 window, R = ceil(3 sqrt(b_max / (2 pi^2)) ppd) with b_max over all channels.
struct CsfTerm {
  double a, b;
};
struct CsfChannel {
  CsfTerm t[2];
};
constexpr CsfChannel kCsfA{{{1.0, 0.0047}, {0.0, 1e-5}}};
constexpr CsfChannel kCsfRg{{{1.0, 0.0053}, {0.0, 1e-5}}};
constexpr CsfChannel kCsfBy{{{34.1, 0.04}, {13.5, 0.025}}};

int csfRadius(double ppd) {
  const double b_max = 0.04;
  return int(std::ceil(3.0 * std::sqrt(b_max / (2.0 * std::numbers::pi * std::numbers::pi)) * ppd));
}

Plane csfFilter(const Plane& in, int w, int h, const CsfChannel& ch, double ppd) {
  const int r = csfRadius(ppd);
  const double pi2 = std::numbers::pi * std::numbers::pi;
  std::vector<double> e[2];
  double weight[2], total = 0;
  for (int k = 0; k < 2; ++k) {
    e[k].resize(size_t(2 * r + 1));
    double s = 0;
    for (int i = -r; i <= r; ++i) {
      const double xd = double(i) / ppd;
      e[k][size_t(i + r)] = std::exp(-pi2 * xd * xd / ch.t[k].b);
      s += e[k][size_t(i + r)];
    }
    weight[k] = ch.t[k].a * std::sqrt(std::numbers::pi / ch.t[k].b);
    total += weight[k] * s * s;  // the 2D sum of the separable term
  }
  Plane out(in.size(), 0.0f);
  for (int k = 0; k < 2; ++k) {
    if (weight[k] == 0.0) continue;
    std::vector<double> kx = e[k];
    for (double& v : kx) v *= weight[k] / total;
    const Plane part = convolveSeparable(in, w, h, kx, e[k]);
    for (size_t i = 0; i < out.size(); ++i) out[i] += part[i];
  }
  return out;
}

// Feature detectors (paper section 4.2): first (edges) and second (points) derivative of a Gaussian
// with sd = 0.5 w ppd, w = 0.082 degrees, radius ceil(3 sd); positive weights normalised to sum 1,
// negative to -1. The 2D kernels are separable: derivative profile along x times the Gaussian
// along y (each normalisation factors the same way).
struct FeatureKernels {
  std::vector<double> edge, point, gauss;
};

FeatureKernels featureKernels(double ppd) {
  const double sd = 0.5 * 0.082 * ppd;
  const int r = int(std::ceil(3.0 * sd));
  FeatureKernels k;
  double pos_e = 0, pos_p = 0, neg_p = 0, gsum = 0;
  for (int i = -r; i <= r; ++i) {
    const double g = std::exp(-double(i) * double(i) / (2.0 * sd * sd));
    const double de = -double(i) * g, dp = (double(i) * double(i) / (sd * sd) - 1.0) * g;
    k.gauss.push_back(g);
    k.edge.push_back(de);
    k.point.push_back(dp);
    gsum += g;
    if (de > 0) pos_e += de;
    (dp > 0 ? pos_p : neg_p) += std::fabs(dp);
  }
  for (double& v : k.gauss) v /= gsum;
  for (double& v : k.edge) v /= pos_e;  // the negative half has the same sum (odd profile)
  for (double& v : k.point) v /= v > 0 ? pos_p : neg_p;
  return k;
}

}  // namespace

PreparedFlipImage prepareFlipImage(const RgbPlanes& linear, double ppd) {
  const int w = linear.width, h = linear.height;
  const size_t n = size_t(w) * size_t(h);
  PreparedFlipImage p;
  p.width = w;
  p.height = h;
  Plane yc(n), cx(n), cz(n), lum(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 rgb{std::clamp(double(linear.r[i]), 0.0, 1.0), std::clamp(double(linear.g[i]), 0.0, 1.0),
                   std::clamp(double(linear.b[i]), 0.0, 1.0)};
    const Vec3 o = xyzToYcxcz(linearRgbToXyz(rgb));
    yc[i] = float(o.x);
    cx[i] = float(o.y);
    cz[i] = float(o.z);
    lum[i] = float((o.x + 16.0) / 116.0);  // the achromatic channel normalised to [0, 1]
  }
  const Plane fy = csfFilter(yc, w, h, kCsfA, ppd), fx = csfFilter(cx, w, h, kCsfRg, ppd),
              fz = csfFilter(cz, w, h, kCsfBy, ppd);
  p.lab_l.resize(n);
  p.lab_a.resize(n);
  p.lab_b.resize(n);
  for (size_t i = 0; i < n; ++i) {
    Vec3 rgb = xyzToLinearRgb(ycxczToXyz({fy[i], fx[i], fz[i]}));
    rgb = {std::clamp(rgb.x, 0.0, 1.0), std::clamp(rgb.y, 0.0, 1.0), std::clamp(rgb.z, 0.0, 1.0)};
    const Vec3 hl = huntAdjust(xyzToLab(linearRgbToXyz(rgb)));
    p.lab_l[i] = float(hl.x);
    p.lab_a[i] = float(hl.y);
    p.lab_b[i] = float(hl.z);
  }
  const FeatureKernels k = featureKernels(ppd);
  const Plane ex = convolveSeparable(lum, w, h, k.edge, k.gauss), ey = convolveSeparable(lum, w, h, k.gauss, k.edge);
  const Plane px = convolveSeparable(lum, w, h, k.point, k.gauss), py = convolveSeparable(lum, w, h, k.gauss, k.point);
  p.edge.resize(n);
  p.point.resize(n);
  for (size_t i = 0; i < n; ++i) {
    p.edge[i] = std::hypot(ex[i], ey[i]);
    p.point[i] = std::hypot(px[i], py[i]);
  }
  return p;
}

double flipColorError(double hyab_distance) {
  constexpr double qc = 0.7, pc = 0.4, pt = 0.95;
  const double cmax = std::pow(hyabMaxGreenBlue(), qc);
  const double e = std::pow(hyab_distance, qc);
  const double pccmax = pc * cmax;
  return e < pccmax ? (pt / pccmax) * e : pt + ((e - pccmax) / (cmax - pccmax)) * (1.0 - pt);
}

void combineFlip(const PreparedFlipImage& ref, const PreparedFlipImage& test, FlipMap* out) {
  constexpr double qf = 0.5;
  out->width = ref.width;
  out->height = ref.height;
  out->error.resize(ref.lab_l.size());
  for (size_t i = 0; i < ref.lab_l.size(); ++i) {
    const double d = std::fabs(double(ref.lab_l[i]) - test.lab_l[i]) +
                     std::hypot(double(ref.lab_a[i]) - test.lab_a[i], double(ref.lab_b[i]) - test.lab_b[i]);
    const double ec = flipColorError(d);
    const double df = std::max(std::fabs(double(ref.edge[i]) - test.edge[i]), std::fabs(double(ref.point[i]) - test.point[i]));
    const double ef = std::pow(df / std::numbers::sqrt2, qf);
    out->error[i] = float(std::pow(ec, 1.0 - ef));
  }
}

}  // namespace flip

static bool checkSizes(int wa, int ha, int wb, int hb, std::string* err) {
  if (wa <= 0 || ha <= 0) {
    *err = "FLIP: empty image";
    return false;
  }
  if (wa != wb || ha != hb) {
    *err = "FLIP: image sizes differ (" + std::to_string(wa) + "x" + std::to_string(ha) + " vs " + std::to_string(wb) +
           "x" + std::to_string(hb) + ")";
    return false;
  }
  return true;
}

static RgbPlanes srgbToLinearPlanes(const RgbPlanes& s) {
  RgbPlanes l = s;
  for (std::vector<float>* p : {&l.r, &l.g, &l.b})
    for (float& v : *p) v = float(flip::srgbToLinear(std::clamp(double(v), 0.0, 1.0)));
  return l;
}

bool ldrFlip(const RgbPlanes& reference_srgb, const RgbPlanes& test_srgb, double ppd, FlipMap* out, std::string* err) {
  if (!checkSizes(reference_srgb.width, reference_srgb.height, test_srgb.width, test_srgb.height, err)) return false;
  flip::combineFlip(flip::prepareFlipImage(srgbToLinearPlanes(reference_srgb), ppd),
                    flip::prepareFlipImage(srgbToLinearPlanes(test_srgb), ppd), out);
  return true;
}

// Sanitised linear channel: NaN and negatives -> 0, +Inf -> the largest float.
static double finiteChannel(float v) {
  if (!(v > 0.0f)) return 0.0;
  return std::isinf(v) ? double(std::numeric_limits<float>::max()) : double(v);
}

// The ACES filmic fit (Narkowicz 2016) with its 0.6 pre-exposure folded into the constants, as
// HDR-FLIP uses it: (k0 x^2 + k1 x) / (k3 x^2 + k4 x + k5).
namespace {
constexpr double kAces0 = 0.6 * 0.6 * 2.51, kAces1 = 0.6 * 0.03, kAces3 = 0.6 * 0.6 * 2.43, kAces4 = 0.6 * 0.59,
                 kAces5 = 0.14;
double acesTonemap(double x) { return (kAces0 * x * x + kAces1 * x) / (kAces3 * x * x + kAces4 * x + kAces5); }
double acesInverse(double t) {  // the root x >= 0 of (k0 - k3 t) x^2 + (k1 - k4 t) x - k5 t = 0
  const double c0 = (kAces1 - kAces4 * t) / (kAces0 - kAces3 * t), c1 = (-kAces5 * t) / (kAces0 - kAces3 * t);
  return -0.5 * c0 + std::sqrt(0.25 * c0 * c0 - c1);
}
}  // namespace

// Runs body(0 .. count-1) on up to workerCount(0) threads (exposures are independent).
static void forEachExposure(int count, const std::function<void(int)>& body) {
  const int threads = std::max(1, std::min(count, workerCount(0)));
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&] {
      for (int k = next++; k < count; k = next++) body(k);
    });
  for (int k = next++; k < count; k = next++) body(k);
  for (std::thread& th : pool) th.join();
}

FlipExposures hdrFlipExposures(const FloatImage& reference) {
  const size_t n = size_t(reference.width) * size_t(reference.height);
  std::vector<double> lum(n);
  double min_positive = 0;
  for (size_t i = 0; i < n; ++i) {
    const float* p = &reference.rgba[4 * i];
    lum[i] = 0.2126 * finiteChannel(p[0]) + 0.7152 * finiteChannel(p[1]) + 0.0722 * finiteChannel(p[2]);
    if (lum[i] > 0 && (min_positive == 0 || lum[i] < min_positive)) min_positive = lum[i];
  }
  FlipExposures e;
  if (n == 0 || min_positive == 0) return e;  // black reference: one range [0, 0], two exposures
  std::sort(lum.begin(), lum.end());
  double median = n % 2 ? lum[n / 2] : 0.5 * (lum[n / 2 - 1] + lum[n / 2]);
  if (median <= 0) median = min_positive;
  const double x85 = acesInverse(0.85);
  e.start = std::log2(x85 / lum.back());
  e.stop = std::log2(x85 / median);
  e.count = std::max(2, int(std::ceil(e.stop - e.start)));
  return e;
}

/// Planes of f(channel) for every pixel's R, G and B.
template <typename ChannelFn>
static RgbPlanes mapChannels(const FloatImage& img, ChannelFn f) {
  RgbPlanes p;
  p.width = img.width;
  p.height = img.height;
  const size_t n = size_t(img.width) * size_t(img.height);
  p.r.resize(n);
  p.g.resize(n);
  p.b.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const float* c = &img.rgba[4 * i];
    p.r[i] = float(f(c[0]));
    p.g[i] = float(f(c[1]));
    p.b[i] = float(f(c[2]));
  }
  return p;
}

static RgbPlanes toneMapped(const FloatImage& img, double exposure) {
  const double scale = std::exp2(exposure);
  return mapChannels(img, [scale](float c) { return std::clamp(acesTonemap(scale * finiteChannel(c)), 0.0, 1.0); });
}

HdrFlipReference::HdrFlipReference(const FloatImage& reference, double ppd) : ppd_(ppd), exposures_(hdrFlipExposures(reference)) {
  width_ = reference.width;
  height_ = reference.height;
  prepared_.resize(size_t(exposures_.count));
  forEachExposure(exposures_.count, [&](int k) { prepared_[size_t(k)] = flip::prepareFlipImage(toneMapped(reference, exposureAt(k)), ppd_); });
}

double HdrFlipReference::exposureAt(int k) const {
  return exposures_.start + (exposures_.stop - exposures_.start) * double(k) / double(exposures_.count - 1);
}

bool HdrFlipReference::evaluate(const FloatImage& test, FlipMap* out, std::string* err) const {
  if (!checkSizes(width_, height_, test.width, test.height, err)) return false;
  out->width = width_;
  out->height = height_;
  out->error.assign(size_t(width_) * size_t(height_), 0.0f);
  std::vector<FlipMap> maps(size_t(exposures_.count));
  forEachExposure(exposures_.count, [&](int k) {
    flip::combineFlip(prepared_[size_t(k)], flip::prepareFlipImage(toneMapped(test, exposureAt(k)), ppd_), &maps[size_t(k)]);
  });
  for (const FlipMap& one : maps)
    for (size_t i = 0; i < one.error.size(); ++i) out->error[i] = std::max(out->error[i], one.error[i]);
  return true;
}

bool hdrFlip(const FloatImage& reference, const FloatImage& test, double ppd, FlipMap* out, FlipExposures* exposures,
             std::string* err) {
  if (!checkSizes(reference.width, reference.height, test.width, test.height, err)) return false;
  const HdrFlipReference ref(reference, ppd);
  if (exposures) *exposures = ref.exposures();
  return ref.evaluate(test, out, err);
}

static RgbPlanes compareTonemapLinear(const FloatImage& img) {
  return mapChannels(img, [](float c) { return flip::srgbToLinear(tonemapForPsnr(c)); });
}

LdrFlipReference::LdrFlipReference(const FloatImage& reference, double ppd)
    : ppd_(ppd), width_(reference.width), height_(reference.height),
      prepared_{flip::prepareFlipImage(compareTonemapLinear(reference), ppd)} {}

LdrFlipReference::~LdrFlipReference() = default;
HdrFlipReference::~HdrFlipReference() = default;

bool LdrFlipReference::evaluate(const FloatImage& test, FlipMap* out, std::string* err) const {
  if (!checkSizes(width_, height_, test.width, test.height, err)) return false;
  flip::combineFlip(prepared_[0], flip::prepareFlipImage(compareTonemapLinear(test), ppd_), out);
  return true;
}

bool ldrFlipOfHdr(const FloatImage& reference, const FloatImage& test, double ppd, FlipMap* out, std::string* err) {
  if (!checkSizes(reference.width, reference.height, test.width, test.height, err)) return false;
  return LdrFlipReference(reference, ppd).evaluate(test, out, err);
}

std::vector<unsigned char> flipMapToRgb8(const FlipMap& map) {
  // Key colours of the magma colour map at 0, 1/6, ..., 1, interpolated linearly.
  static const double kKeys[7][3] = {{0, 0, 4},       {40, 17, 89},    {114, 31, 129}, {183, 55, 121},
                                     {241, 96, 93},   {254, 175, 119}, {252, 253, 191}};
  std::vector<unsigned char> out(map.error.size() * 3);
  for (size_t i = 0; i < map.error.size(); ++i) {
    const double t = std::clamp(double(map.error[i]), 0.0, 1.0) * 6.0;
    const int k = std::min(5, int(t));
    const double f = t - k;
    for (int c = 0; c < 3; ++c) out[3 * i + size_t(c)] = (unsigned char)std::lround(kKeys[k][c] + f * (kKeys[k + 1][c] - kKeys[k][c]));
  }
  return out;
}

}  // namespace tileshade
