// scene/flip_color.cpp — the colour spaces of FLIP (Andersson et al. 2020, section 4.1): the paper's matrices and formulas.
#include "scene/flip_color.h"

#include <cmath>

namespace tileshade::flip {

double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

double linearToSrgb(double c) { return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

Vec3 linearRgbToXyz(Vec3 c) {
  return {0.4124564 * c.x + 0.3575761 * c.y + 0.1804375 * c.z, 0.2126729 * c.x + 0.7151522 * c.y + 0.0721750 * c.z,
          0.0193339 * c.x + 0.1191920 * c.y + 0.9503041 * c.z};
}

Vec3 xyzToLinearRgb(Vec3 c) {
  return {3.2404542 * c.x - 1.5371385 * c.y - 0.4985314 * c.z, -0.9692660 * c.x + 1.8760108 * c.y + 0.0415560 * c.z,
          0.0556434 * c.x - 0.2040259 * c.y + 1.0572252 * c.z};
}

static Vec3 whiteXyz() { return linearRgbToXyz({1.0, 1.0, 1.0}); }

Vec3 xyzToYcxcz(Vec3 c) {
  const Vec3 w = whiteXyz();
  const double x = c.x / w.x, y = c.y / w.y, z = c.z / w.z;
  return {116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)};
}

Vec3 ycxczToXyz(Vec3 c) {
  const Vec3 w = whiteXyz();
  const double y = (c.x + 16.0) / 116.0, cx = c.y / 500.0, cz = c.z / 200.0;
  return {(y + cx) * w.x, y * w.y, (y - cz) * w.z};
}

Vec3 xyzToLab(Vec3 c) {
  const Vec3 w = whiteXyz();
  constexpr double delta = 6.0 / 29.0;
  auto f = [](double t) {
    return t > delta * delta * delta ? std::cbrt(t) : t / (3.0 * delta * delta) + 4.0 / 29.0;
  };
  const double fx = f(c.x / w.x), fy = f(c.y / w.y), fz = f(c.z / w.z);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

Vec3 huntAdjust(Vec3 lab) { return {lab.x, 0.01 * lab.x * lab.y, 0.01 * lab.x * lab.z}; }

double hyab(Vec3 a, Vec3 b) { return std::fabs(a.x - b.x) + std::hypot(a.y - b.y, a.z - b.z); }

double hyabMaxGreenBlue() {
  return hyab(huntAdjust(xyzToLab(linearRgbToXyz({0.0, 1.0, 0.0}))),
              huntAdjust(xyzToLab(linearRgbToXyz({0.0, 0.0, 1.0}))));
}

}  // namespace tileshade::flip
