// tests/test_cull_cones.cpp — normal cones from GB0 bytes and the back-facing light test (cull_volume.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_setup.h"
#include "tests/cull_test_helpers.h"

using namespace tileshade;
using namespace tileshade::cull_test;

namespace {

constexpr int kSw = 32, kSh = 16, kStride = 40;  // a subtile inside a wider buffer

// A subtile's GB0/Z (stride kStride) and the decoded (double) normals of its non-sky pixels.
struct NormalSet {
  std::vector<uint32_t> gb0 = std::vector<uint32_t>(kStride * kSh, 0x00FFFFFFu);
  std::vector<uint32_t> z = std::vector<uint32_t>(kStride * kSh, 0xFFFFFF00u);
  std::vector<glm::dvec3> normals;
  NormalCone cone() const { return normalConeFromGB0(gb0.data(), z.data(), kStride, kSw, kSh); }
  void set(int x, int y, const glm::dvec3& n, uint32_t zword = test::packZ(1000, 0)) {
    const glm::u8vec3 b = test::encodeNormal(n);
    gb0[size_t(y * kStride + x)] = test::packBytes(b.x, b.y, b.z, 77);
    z[size_t(y * kStride + x)] = zword;
    normals.push_back(test::decodeNormal(b));
  }
};

// kind 0: tight cone, 1: wide cone, 2: opposing normals, 3: all sky. Some sky pixels throughout;
// pixels outside the 32 x 16 window (in the stride padding) carry garbage that must be ignored.
NormalSet randomNormals(Rng& r, int kind, const glm::dvec3& axis) {
  NormalSet s;
  const double spread = kind == 0 ? glm::radians(uni(r, 0.0, 10.0)) : glm::radians(uni(r, 10.0, 80.0));
  for (int y = 0; y < kSh; ++y) {
    for (int x = kSw; x < kStride; ++x) {
      s.gb0[size_t(y * kStride + x)] = 0x000000FFu;
      s.z[size_t(y * kStride + x)] = test::packZ(5, 0);
    }
    for (int x = 0; x < kSw; ++x) {
      if (kind == 3 || uniInt(r, 0, 7) == 0) {
        s.z[size_t(y * kStride + x)] = 0xFFFFFF00u | uint32_t(uniInt(r, 0, 255));  // sky, any stencil
        continue;
      }
      const glm::dvec3 base = kind == 2 && (x + y) % 2 ? -axis : axis;
      s.set(x, y, tilt(r, base, kind == 2 ? uni(r, 0.0, 0.2) : uni(r, 0.0, spread)), 0xFFFFFEFFu);
    }
  }
  return s;
}

FrameLight pointAt(const glm::vec3& p) {
  FrameLight f;
  f.type = TS_LIGHT_POINT;
  f.seg_a = f.seg_b = f.sphere_center = p;
  f.reach = f.sphere_radius = 100.0f;
  return f;
}

}  // namespace

TEST_CASE("normalConeFromGB0 contains every decoded normal and rejects spreads of 90 degrees", "[cull]") {
  Rng rng(31);
  int usable[4] = {0, 0, 0, 0};
  for (int i = 0; i < 400; ++i) {
    const int kind = i % 4;
    const NormalSet s = randomNormals(rng, kind, unitVec(rng));
    const NormalCone c = s.cone();
    usable[kind] += c.usable;
    if (!c.usable) continue;
    REQUIRE(std::fabs(glm::length(c.axis) - 1.0f) < 1e-5f);
    REQUIRE(c.cos_alpha > 0.0f);
    for (const glm::dvec3& n : s.normals) REQUIRE(glm::dot(glm::dvec3(c.axis), n) >= double(c.cos_alpha));
  }
  CHECK(usable[0] == 100);  // tight cones are always usable
  CHECK(usable[1] > 30);    // wide ones often (the spread is up to 80 degrees from the axis)
  CHECK(usable[2] == 0);    // opposing normals never
  CHECK(usable[3] == 0);    // no pixels: never
}

TEST_CASE("normalConeFromGB0 of a flat wall is its normal widened by a small margin", "[cull]") {
  NormalSet s;
  for (int y = 0; y < kSh; ++y)
    for (int x = 0; x < kSw; ++x) s.set(x, y, {0.0, 0.0, 1.0});
  const NormalCone c = s.cone();
  REQUIRE(c.usable);
  CHECK(glm::length(glm::dvec3(c.axis) - s.normals[0]) < 1e-6);
  CHECK(c.cos_alpha < 1.0f);
  CHECK(c.cos_alpha > std::cos(0.01f));
}

TEST_CASE("normalConeFromByteBox contains every normal whose bytes lie in the box, and a wall's is its normal", "[cull]") {
  // Boxes around random normals, from a point to 60 bytes a side; every corner and 600 random
  // byte triples of each box, decoded and normalised as the kernel decodes (the test's double).
  Rng rng(47);
  int usable = 0, tested = 0;
  for (int i = 0; i < 300; ++i) {
    const glm::u8vec3 c = test::encodeNormal(unitVec(rng));
    uint32_t lo = 0, hi = 0;
    int lo_b[3], hi_b[3];
    for (int k = 0; k < 3; ++k) {
      const int spread = i % 3 == 0 ? 0 : uniInt(rng, 0, 60);
      lo_b[k] = std::max(0, int(c[k]) - uniInt(rng, 0, spread));
      hi_b[k] = std::min(255, int(c[k]) + uniInt(rng, 0, spread));
      lo |= uint32_t(lo_b[k]) << (8 * k);
      hi |= uint32_t(hi_b[k]) << (8 * k);
    }
    const NormalCone cone = normalConeFromByteBox(lo, hi);
    if (i % 3 == 0) REQUIRE(cone.usable);  // one normal: always usable
    if (!cone.usable) continue;
    ++usable;
    REQUIRE(std::fabs(glm::length(cone.axis) - 1.0f) < 1e-5f);
    for (int j = 0; j < 608; ++j) {
      glm::u8vec3 b;
      for (int k = 0; k < 3; ++k)
        b[k] = uint8_t(j < 8 ? (j >> k & 1 ? hi_b[k] : lo_b[k]) : uniInt(rng, lo_b[k], hi_b[k]));
      ++tested;
      REQUIRE(glm::dot(glm::dvec3(cone.axis), test::decodeNormal(b)) >= double(cone.cos_alpha));
    }
    if (i % 3 == 0) {  // a flat wall: its normal, widened by the margin only
      CHECK(glm::length(glm::dvec3(cone.axis) - test::decodeNormal(c)) < 1e-6);
      CHECK(cone.cos_alpha > std::cos(0.01f));
    }
  }
  CHECK(usable > 200);
  CHECK(tested > 100000);
  // A box reaching across the origin of normal space holds opposite normals: never usable; nor a
  // box with no live pixel (lo above hi).
  CHECK_FALSE(normalConeFromByteBox(0x00101010u, 0x00F0F0F0u).usable);
  CHECK_FALSE(normalConeFromByteBox(0x00FFFFFFu, 0x00000000u).usable);
}

TEST_CASE("lightBehindNormalCone is true only when N.L <= 0 for every normal and region point", "[cull]") {
  const View v = makeView(false);
  Rng rng(4242);
  int culled[3] = {0, 0, 0}, tested = 0, failures = 0;
  for (int si = 0; si < 240; ++si) {
    const int tx = uniInt(rng, 0, kW / kSw - 1) * kSw, ty = uniInt(rng, 0, kH / kSh - 1) * kSh;
    const double d = logUni(rng, 1.0, 150.0);
    const Rect q{tx, ty, tx + kSw, ty + kSh, depthAt(v, d), depthAt(v, d * uni(rng, 1.0, 1.3))};
    const std::array<glm::dvec3, 8> corners = exactCorners(v, q);
    const glm::dvec3 mid = (corners[0] + corners[7]) * 0.5;
    const NormalSet s = randomNormals(rng, si % 3, unitVec(rng));
    const NormalCone cone = s.cone();
    LightList list;
    for (int i = 0; i < 60; ++i) {
      const glm::dvec3 p = mid + v.rel.position + unitVec(rng) * logUni(rng, 0.05, 80.0);
      const double R = logUni(rng, 0.1, 200.0);
      const int t = i % 3;
      list.lights.push_back(t == 0   ? makePointLight(p, {1, 1, 1}, 1, R)
                            : t == 1 ? makeSpotLight(p, unitVec(rng), 10, 40, {1, 1, 1}, 1, R)
                                     : makeLineLight(p, p + unitVec(rng) * logUni(rng, 1e-3, 20.0), {1, 1, 1}, 1, R));
    }
    FrameSetup fs;
    std::string err;
    REQUIRE(prepareFrame(v.g, list, &fs, &err, false));
    const RegionBounds rb = bounds(v, q);
    std::vector<glm::dvec3> points(corners.begin(), corners.end());
    for (int i = 0; i < 16; ++i) points.push_back(position(v, randomSample(rng, q)));
    for (const auto& per_type : fs.lights)
      for (const FrameLight& f : per_type) {
        ++tested;
        if (!lightBehindNormalCone(f, cone, rb)) continue;
        const Light& l = list.lights[f.file_index];
        ++culled[int(l.type)];
        // N . (X - P) is linear in P and in X: its maximum over the region and the light's points
        // is at a region corner and (line) an end of the segment, which `points` and the ends cover.
        // A line's segment is the one the kernel shades: prepareFrame clips it to the view volume
        // grown by the radius (every lit pixel's closest point lies on that part).
        const glm::dvec3 a = l.type == LightType::Line ? glm::dvec3(f.seg_a) : l.position - fs.camera.position;
        const glm::dvec3 b = l.type == LightType::Line ? glm::dvec3(f.seg_b) : l.position - fs.camera.position;
        for (const glm::dvec3& n : s.normals)
          for (const glm::dvec3& p : points) {
            failures += glm::dot(n, a - p) > 0.0;
            failures += glm::dot(n, b - p) > 0.0;
          }
      }
  }
  CHECK(failures == 0);
  INFO("culled point " << culled[0] << " spot " << culled[1] << " line " << culled[2] << " of " << tested);
  for (const int c : culled) CHECK(c > 100);
}

TEST_CASE("lightBehindNormalCone culls a light behind a wall and keeps one in front", "[cull]") {
  const View v = makeView(false, {0.0, 0.0, 0.0}, {0.0, 0.0, -1.0});
  const Rect q{640, 352, 672, 368, depthAt(v, 5.0), depthAt(v, 5.0)};  // a subtile of a wall at z = -5
  const RegionBounds rb = bounds(v, q);
  NormalSet s;
  for (int y = 0; y < kSh; ++y)
    for (int x = 0; x < kSw; ++x) s.set(x, y, {0.0, 0.0, 1.0});
  const NormalCone cone = s.cone();
  REQUIRE(cone.usable);
  const glm::vec3 c = rb.center;
  CHECK(lightBehindNormalCone(pointAt(c + glm::vec3(0, 0, -10)), cone, rb));
  CHECK_FALSE(lightBehindNormalCone(pointAt(c + glm::vec3(0, 0, 10)), cone, rb));
  CHECK_FALSE(lightBehindNormalCone(pointAt(c + glm::vec3(10, 0, 0)), cone, rb));  // grazing
  CHECK_FALSE(lightBehindNormalCone(pointAt(c), cone, rb));                        // inside the region
  // A line behind the wall whose far end comes round to the front is kept.
  FrameLight line = pointAt(c + glm::vec3(0, 0, -10));
  line.type = TS_LIGHT_LINE;
  CHECK(lightBehindNormalCone(line, cone, rb));
  line.seg_b = c + glm::vec3(0, 0, 3);
  CHECK_FALSE(lightBehindNormalCone(line, cone, rb));
  // NaN and unusable cones never cull.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  CHECK_FALSE(lightBehindNormalCone(pointAt(glm::vec3(nan, 0, -15)), cone, rb));
  FrameLight nan_margin = pointAt(c + glm::vec3(0, 0, -10));
  nan_margin.margin = nan;
  CHECK_FALSE(lightBehindNormalCone(nan_margin, cone, rb));
  CHECK_FALSE(lightBehindNormalCone(pointAt(c + glm::vec3(0, 0, -10)), NormalCone{}, rb));
}

TEST_CASE("normal-cone threshold c culls only lights with N.L <= c at every normal and region point, a superset of shipping", "[cull]") {
  // c = 0 is the shipping test's constants exactly (the margin of the test, 2e-3 rad).
  const NormalConeTest ship = NormalConeTest::forMaxNL(0.0);
  CHECK(ship.cos_margin == std::cos(2e-3f));
  CHECK(ship.sin_margin == std::sin(2e-3f));
  CHECK(ship.min_sin == 0.0f);
  const View v = makeView(false);
  for (const double c : {0.05, 0.3}) {
    const NormalConeTest loose = NormalConeTest::forMaxNL(c);
    Rng rng(977);
    int culled_ship = 0, culled_loose = 0, missing = 0, failures = 0;
    double worst_nl = -1;
    for (int si = 0; si < 160; ++si) {
      const int tx = uniInt(rng, 0, kW / kSw - 1) * kSw, ty = uniInt(rng, 0, kH / kSh - 1) * kSh;
      const double d = logUni(rng, 1.0, 150.0);
      const Rect q{tx, ty, tx + kSw, ty + kSh, depthAt(v, d), depthAt(v, d * uni(rng, 1.0, 1.3))};
      const std::array<glm::dvec3, 8> corners = exactCorners(v, q);
      const glm::dvec3 mid = (corners[0] + corners[7]) * 0.5;
      const NormalSet s = randomNormals(rng, si % 2, unitVec(rng));
      const NormalCone cone = s.cone();
      LightList list;
      for (int i = 0; i < 60; ++i) {
        const glm::dvec3 p = mid + v.rel.position + unitVec(rng) * logUni(rng, 0.05, 80.0);
        const double R = logUni(rng, 0.1, 200.0);
        list.lights.push_back(i % 2 ? makePointLight(p, {1, 1, 1}, 1, R)
                                    : makeLineLight(p, p + unitVec(rng) * logUni(rng, 1e-3, 20.0), {1, 1, 1}, 1, R));
      }
      FrameSetup fs;
      std::string err;
      REQUIRE(prepareFrame(v.g, list, &fs, &err, false));
      const RegionBounds rb = bounds(v, q);
      std::vector<glm::dvec3> points(corners.begin(), corners.end());
      for (int i = 0; i < 16; ++i) points.push_back(position(v, randomSample(rng, q)));
      for (const auto& per_type : fs.lights)
        for (const FrameLight& f : per_type) {
          const bool by_ship = lightBehindNormalCone(f, cone, rb, ship);
          const bool by_loose = lightBehindNormalCone(f, cone, rb, loose);
          culled_ship += by_ship;
          culled_loose += by_loose;
          missing += by_ship && !by_loose;
          if (!by_loose) continue;
          // N . L at every normal, region point and 9 points of the light (its ends included).
          const Light& l = list.lights[f.file_index];
          const glm::dvec3 a = l.type == LightType::Line ? glm::dvec3(f.seg_a) : l.position - fs.camera.position;
          const glm::dvec3 b = l.type == LightType::Line ? glm::dvec3(f.seg_b) : a;
          for (int k = 0; k <= 8; ++k) {
            const glm::dvec3 x = a + (b - a) * (k / 8.0);
            for (const glm::dvec3& n : s.normals)
              for (const glm::dvec3& p : points) {
                const double nl = glm::dot(n, glm::normalize(x - p));
                worst_nl = std::max(worst_nl, nl);
                failures += nl > c;
              }
          }
        }
    }
    INFO("c " << c << ": culled " << culled_loose << " (shipping " << culled_ship << "), largest N.L of a culled light "
              << worst_nl);
    CHECK(failures == 0);
    CHECK(missing == 0);
    CHECK(culled_loose > culled_ship);
    CHECK(worst_nl > 0.0);  // it does cull lights that light the region a little
  }
}
