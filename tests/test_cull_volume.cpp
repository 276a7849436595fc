// tests/test_cull_volume.cpp — region bounds and the conservative light tests of overlay_runtime/cull_volume.h.
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <sstream>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_setup.h"
#include "tests/cull_test_helpers.h"

using namespace tileshade;
using namespace tileshade::cull_test;

namespace {

// CULL_STRESS=n multiplies the brute-force region counts (default 1, for a quick run).
int stressScale() {
  const char* s = std::getenv("CULL_STRESS");
  return s ? std::max(1, std::atoi(s)) : 1;
}

double planeAt(const glm::vec4& p, const glm::dvec3& x) { return glm::dot(glm::dvec3(glm::vec3(p)), x) + double(p.w); }

const char* typeName(LightType t) { return t == LightType::Point ? "point" : t == LightType::Spot ? "spot" : "line"; }

struct BruteStats {
  int tested[3] = {0, 0, 0}, culled[3] = {0, 0, 0}, failures = 0;
  std::string first_failure;
};

// For `regions` random regions and `lights` random lights each (via prepareFrame, so with the real
// volumes and margins), every light lightTouchesRegion rejects must light no sample of the region.
BruteStats bruteForce(const View& v, uint64_t seed, int regions, int lights) {
  Rng rng(seed);
  BruteStats st;
  for (int ri = 0; ri < regions; ++ri) {
    const Rect q = randomRect(rng, v);
    const std::array<glm::dvec3, 8> corners = exactCorners(v, q);
    LightList list;
    for (int i = 0; i < lights; ++i) {
      const glm::dvec3 anchor = uniInt(rng, 0, 1) ? corners[size_t(uniInt(rng, 0, 7))] : position(v, randomSample(rng, q));
      list.lights.push_back(randomLight(rng, v, anchor));
    }
    FrameSetup fs;
    std::string err;
    REQUIRE(prepareFrame(v.g, list, &fs, &err, /*camera_cull=*/false));
    const RegionBounds rb = regionBounds(fs.camera, kW, kH, q.x0, q.y0, q.x1, q.y1, q.zmin, q.zmax);
    for (const auto& per_type : fs.lights)
      for (const FrameLight& f : per_type) {
        const Light& src = list.lights[f.file_index];
        const int t = int(src.type);
        ++st.tested[t];
        if (lightTouchesRegion(f, rb)) continue;
        ++st.culled[t];
        const ExactLight e = exactLight(src, fs.camera.position);
        bool lit = false;
        glm::dvec3 where;
        searchLitSample(v, q, e, rng, 48, &lit, &where);
        if (lit && st.failures++ == 0) {
          std::ostringstream os;
          os << typeName(src.type) << " light R=" << src.radius << " outer=" << src.outer_angle_deg
             << " culled from rect [" << q.x0 << "," << q.x1 << ")x[" << q.y0 << "," << q.y1 << ") z [" << q.zmin
             << "," << q.zmax << "] but lights (" << where.x << "," << where.y << "," << where.z
             << "), att " << attenuation(e, where);
          st.first_failure = os.str();
        }
      }
  }
  return st;
}

FrameLight pointLight(const glm::vec3& c, float r) {
  FrameLight f;
  f.type = TS_LIGHT_POINT;
  f.seg_a = f.seg_b = f.sphere_center = c;
  f.reach = f.sphere_radius = r;
  return f;
}

}  // namespace

TEST_CASE("regionBounds contains every pixel centre of the region", "[cull]") {
  for (const bool ortho : {false, true}) {
    const View v = makeView(ortho);
    Rng rng(ortho ? 11 : 7);
    for (int ri = 0; ri < 300; ++ri) {
      const Rect q = randomRect(rng, v);
      const RegionBounds rb = bounds(v, q);
      const std::array<glm::dvec3, 8> c = exactCorners(v, q);
      double scale = 0.0;
      glm::dvec3 centroid(0.0);
      for (const glm::dvec3& k : c) scale = std::max(scale, glm::length(k)), centroid += k * 0.125;
      const double tol = 1e-6 * scale + 1e-9;
      INFO("ortho " << ortho << " rect " << q.x0 << "," << q.y0 << "," << q.x1 << "," << q.y1 << " z " << q.zmin << ".." << q.zmax);
      for (int k = 0; k < 8; ++k) REQUIRE(glm::length(glm::dvec3(rb.corners[k]) - c[size_t(k)]) <= tol);
      for (const glm::vec4& p : rb.planes) {
        REQUIRE(std::fabs(glm::length(glm::vec3(p)) - 1.0f) < 1e-5f);
        REQUIRE(planeAt(p, centroid) >= -tol);
      }
      if (!ortho)  // perspective side planes pass through the eye
        for (int i = 0; i < 4; ++i) REQUIRE(std::fabs(rb.planes[i].w) <= tol);
      if (q.zmin == q.zmax)  // flat slice: near and far coincide with opposite normals
        REQUIRE(glm::dot(glm::vec3(rb.planes[4]), glm::vec3(rb.planes[5])) < -0.9999f);
      for (int i = 0; i < 64; ++i) {
        const glm::dvec3 p = position(v, randomSample(rng, q));
        for (const glm::vec4& pl : rb.planes) REQUIRE(planeAt(pl, p) >= -tol);
        for (int a = 0; a < 3; ++a) {
          REQUIRE(p[a] >= double(rb.aabb_min[a]) - tol);
          REQUIRE(p[a] <= double(rb.aabb_max[a]) + tol);
        }
        REQUIRE(glm::length(p - glm::dvec3(rb.center)) <= double(rb.radius) + tol);
      }
      for (const glm::dvec3& k : c) REQUIRE(glm::length(k - glm::dvec3(rb.center)) <= double(rb.radius));
    }
  }
}

TEST_CASE("lightTouchesRegion never culls a light that lights a sample (perspective)", "[cull]") {
  struct Cam { glm::dvec3 eye, target; double fov, z_far; };
  const Cam cams[] = {{{3.0, 2.0, 10.0}, {0.0, 0.5, 0.0}, 60.0, kFar},
                      {{-40.0, 7.0, 25.0}, {10.0, -3.0, -30.0}, 110.0, 5000.0}};
  for (int ci = 0; ci < 2; ++ci) {
    const View v = makeView(false, cams[ci].eye, cams[ci].target, cams[ci].fov, cams[ci].z_far);
    const BruteStats st = bruteForce(v, 1234 + uint64_t(ci), ci == 0 ? 60 * stressScale() : 30 * stressScale(), 1200);
    INFO("camera " << ci << ": " << st.first_failure);
    CHECK(st.failures == 0);
    for (int t = 0; t < 3; ++t) {
      INFO("type " << t << ": " << st.culled[t] << " of " << st.tested[t] << " culled");
      CHECK(st.culled[t] > st.tested[t] / 5);  // the test exercises real culling
    }
  }
}

TEST_CASE("lightTouchesRegion never culls a light that lights a sample (orthographic)", "[cull]") {
  const View v = makeView(true);
  const BruteStats st = bruteForce(v, 99, 30 * stressScale(), 800);
  INFO(st.first_failure);
  CHECK(st.failures == 0);
  for (int t = 0; t < 3; ++t) CHECK(st.culled[t] > st.tested[t] / 5);
}

TEST_CASE("prepareFrame camera cull drops only lights that light no screen sample", "[cull]") {
  const View v = makeView(false);
  Rng rng(5);
  const Rect screen{0, 0, kW, kH, 0, kMaxGeometryDepth24};
  const std::array<glm::dvec3, 8> corners = exactCorners(v, screen);
  LightList list;
  for (int i = 0; i < 3000; ++i) {
    const glm::dvec3 anchor = uniInt(rng, 0, 1) ? corners[size_t(uniInt(rng, 0, 7))] : position(v, randomSample(rng, screen));
    list.lights.push_back(randomLight(rng, v, anchor));
  }
  FrameSetup fs;
  std::string err;
  REQUIRE(prepareFrame(v.g, list, &fs, &err));
  std::vector<bool> kept(list.lights.size(), false);
  for (const auto& per_type : fs.lights)
    for (const FrameLight& f : per_type) kept[f.file_index] = true;
  int dropped = 0, failures = 0;
  for (size_t i = 0; i < list.lights.size(); ++i) {
    if (kept[i]) continue;
    ++dropped;
    bool lit = false;
    glm::dvec3 where;
    searchLitSample(v, screen, exactLight(list.lights[i], fs.camera.position), rng, 64, &lit, &where);
    failures += lit;
  }
  CHECK(failures == 0);
  CHECK(dropped > 300);
  CHECK(size_t(dropped) == fs.lights_outside_camera);
}

TEST_CASE("lightTouchesRegion culls a large sphere at a tile corner that passes all six planes", "[cull]") {
  // Camera at the origin looking down -z: camera-relative space is view space.
  const View v = makeView(false, {0.0, 0.0, 0.0}, {0.0, 0.0, -1.0});
  const Rect q{896, 128, 960, 192, depthAt(v, 5.0), depthAt(v, 6.0)};  // upper-right quadrant tile
  const RegionBounds rb = bounds(v, q);
  const std::array<glm::dvec3, 8> c = exactCorners(v, q);
  // K: the far, right (x1), top (y0) corner; it lies on the right (1) and top (2) planes.
  const glm::dvec3 K = c[5];
  const glm::dvec3 nr = glm::normalize(glm::dvec3(glm::vec3(rb.planes[1])));
  const glm::dvec3 nt = glm::normalize(glm::dvec3(glm::vec3(rb.planes[2])));
  const double r = 2.0, s = 0.9 * r, k = glm::dot(nr, nt);
  // c - K = -a (nr + nt) is in the normal cone {-nr, -nt} of the wedge's edge, so the distance from
  // the centre to the wedge (which contains the frustum) is |c - K| = s sqrt(2 / (1 + k)).
  const glm::dvec3 centre = K - (nr + nt) * (s / (1.0 + k));
  const double wedge_dist = s * std::sqrt(2.0 / (1.0 + k));
  REQUIRE(wedge_dist > 1.1 * r);
  const FrameLight f = pointLight(glm::vec3(centre), float(r));
  for (const glm::vec4& p : rb.planes) REQUIRE(planeAt(p, centre) >= -r);  // each plane alone keeps it
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) REQUIRE(glm::length(position(v, randomSample(rng, q)) - centre) > r);
  CHECK_FALSE(lightTouchesRegion(f, rb));
  // The same sphere moved to touch the corner is kept.
  CHECK(lightTouchesRegion(pointLight(glm::vec3(K - (nr + nt) * (0.5 * r / (1.0 + k))), float(r)), rb));
}

TEST_CASE("lightTouchesRegion keeps every light type with a NaN centre", "[cull]") {
  const View v = makeView(false);
  const RegionBounds rb = bounds(v, Rect{640, 320, 704, 384, depthAt(v, 5.0), depthAt(v, 8.0)});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const glm::vec3 far_away(1e5f, 1e5f, 1e5f);
  for (const uint8_t type : {uint8_t(TS_LIGHT_POINT), uint8_t(TS_LIGHT_SPOT), uint8_t(TS_LIGHT_LINE)}) {
    for (int which = 0; which < 3; ++which) {
      FrameLight f = pointLight(far_away, 1.0f);
      f.type = type;
      f.spot_axis = glm::vec3(0, 0, 1);
      f.spot_cos_outer = 0.9f, f.spot_sin_outer = std::sqrt(1.0f - 0.81f);
      REQUIRE_FALSE(lightTouchesRegion(f, rb));  // the finite light is culled
      glm::vec3 bad = far_away;
      bad[which] = nan;
      f.seg_a = f.sphere_center = bad;
      if (type == TS_LIGHT_LINE) f.seg_b = far_away + glm::vec3(1, 0, 0);
      INFO("type " << int(type) << " component " << which);
      CHECK(lightTouchesRegion(f, rb));
    }
    FrameLight g = pointLight(far_away, nan);
    g.type = type;
    CHECK(lightTouchesRegion(g, rb));
  }
}

// (makeCameraRelative refuses such a camera; regionBounds' vector extents must still not cull.)
TEST_CASE("regionBounds of a camera with a NaN matrix entry keeps every light", "[cull]") {
  const View v = makeView(false);
  const Rect q{640, 320, 704, 384, depthAt(v, 5.0), depthAt(v, 8.0)};
  const FrameLight far_light = pointLight(glm::vec3(1e5f, 1e5f, 1e5f), 1.0f);
  REQUIRE_FALSE(lightTouchesRegion(far_light, bounds(v, q)));  // culled by the sound camera
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) {
      CameraRelative rel = v.rel;
      rel.ndc_to_relative[col][row] = std::numeric_limits<double>::quiet_NaN();
      INFO("entry " << col << "," << row);
      const RegionBounds rb = regionBounds(rel, kW, kH, q.x0, q.y0, q.x1, q.y1, q.zmin, q.zmax);
      CHECK(lightTouchesRegion(far_light, rb));
    }
}

TEST_CASE("regionBounds marked finite holds every corner, whatever overflow or NaN the camera gives some corners", "[cull]") {
  // Matrices with entries near the double range: some corners overflow to inf, inf - inf gives
  // NaN at others. A region marked finite must still bound every corner it reports.
  Rng rng(23);
  const double big = std::numeric_limits<double>::max();
  const double values[] = {0.0, 1.0, -1.0, 0.5, big, -big, 1e300, -1e300, 1e-310};
  int finite_regions = 0, not_finite = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    CameraRelative rel;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) rel.ndc_to_relative[c][r] = values[uniInt(rng, 0, 8)];
    rel.relative_to_ndc = glm::dmat4(1.0);
    const RegionBounds rb = regionBounds(rel, kW, kH, 100, 50, 164, 114, 1000u, 9000000u);
    if (rb.inputs_finite != 1) {
      ++not_finite;
      continue;
    }
    ++finite_regions;
    INFO("trial " << trial);
    for (const glm::vec3& k : rb.corners)
      for (int a = 0; a < 3; ++a) {
        REQUIRE(std::isfinite(k[a]));
        REQUIRE(k[a] >= rb.aabb_min[a]);
        REQUIRE(k[a] <= rb.aabb_max[a]);
      }
  }
  CHECK(finite_regions > 100);  // both kinds occur
  CHECK(not_finite > 100);
}

TEST_CASE("clipPlaneCoverage classifications hold at every sample", "[cull]") {
  const View v = makeView(false);
  Rng rng(77);
  int counts[4] = {0, 0, 0, 0}, failures = 0;
  for (int ri = 0; ri < 200; ++ri) {
    const Rect q = randomRect(rng, v);
    const std::array<glm::dvec3, 8> c = exactCorners(v, q);
    const glm::dvec3 mid = (c[0] + c[7]) * 0.5;
    const double size = glm::length(c[7] - c[0]) + 1e-3;
    LightList list;
    for (int i = 0; i < 40; ++i) {
      Light l = makePointLight(mid + v.rel.position, {1, 1, 1}, 1.0, 1.0);
      l.num_clip_planes = uniInt(rng, 0, 4);
      for (int p = 0; p < l.num_clip_planes; ++p) {
        const glm::dvec3 n = unitVec(rng) * uni(rng, 0.5, 3.0);  // not unit: setup normalises
        const glm::dvec3 at = mid + v.rel.position + unitVec(rng) * (size * uni(rng, 0.0, 1.0));
        l.clip_planes[p] = glm::dvec4(n, -glm::dot(n, at));
      }
      list.lights.push_back(l);
    }
    FrameSetup fs;
    std::string err;
    REQUIRE(prepareFrame(v.g, list, &fs, &err, false));
    const RegionBounds rb = bounds(v, q);
    for (const FrameLight& f : fs.lights[TS_LIGHT_POINT]) {
      const Light& l = list.lights[f.file_index];
      const PlaneCoverage cov = clipPlaneCoverage(f, rb);
      ++counts[int(cov)];
      failures += (cov == PlaneCoverage::None) != (l.num_clip_planes == 0);
      if (cov != PlaneCoverage::AllInside && cov != PlaneCoverage::AllOutside) continue;
      auto check = [&](const glm::dvec3& rel) {
        const glm::dvec4 w(rel + v.rel.position, 1.0);  // the file's world-space planes, in double
        bool all_pass = true;
        for (int p = 0; p < l.num_clip_planes; ++p) all_pass &= glm::dot(l.clip_planes[p], w) >= 0.0;
        failures += cov == PlaneCoverage::AllInside ? !all_pass : all_pass;
      };
      for (const glm::dvec3& k : c) check(k);
      for (int i = 0; i < 32; ++i) check(position(v, randomSample(rng, q)));
    }
  }
  CHECK(failures == 0);
  CHECK(counts[int(PlaneCoverage::AllInside)] > 200);
  CHECK(counts[int(PlaneCoverage::AllOutside)] > 200);
  CHECK(counts[int(PlaneCoverage::Partial)] > 200);
}

TEST_CASE("clipPlaneCoverage classifies constructed planes", "[cull]") {
  const View v = makeView(false, {0.0, 0.0, 0.0}, {0.0, 0.0, -1.0});
  const RegionBounds rb = bounds(v, Rect{640, 320, 704, 384, depthAt(v, 5.0), depthAt(v, 8.0)});
  FrameLight f = pointLight(glm::vec3(0, 0, -6), 10.0f);
  CHECK(clipPlaneCoverage(f, rb) == PlaneCoverage::None);
  f.num_planes = 1;
  f.planes[0] = glm::vec4(0, 0, -1, -1);  // lit where z <= -1: the whole region (z in [-8, -5])
  CHECK(clipPlaneCoverage(f, rb) == PlaneCoverage::AllInside);
  f.num_planes = 2;
  f.planes[1] = glm::vec4(0, 0, 1, 2);  // lit where z >= -2: none of it
  CHECK(clipPlaneCoverage(f, rb) == PlaneCoverage::AllOutside);
  f.planes[1] = glm::vec4(0, 0, 1, 6.5f);  // lit where z >= -6.5: part of it
  CHECK(clipPlaneCoverage(f, rb) == PlaneCoverage::Partial);
  f.planes[1] = glm::vec4(0, 0, 1, 5.0f);  // touches the near face exactly: not all inside
  CHECK(clipPlaneCoverage(f, rb) == PlaneCoverage::Partial);
}

namespace {
// The plane test alone (what a classic tiled culler does), for comparison only.
bool planesOnlyKeep(const FrameLight& f, const RegionBounds& rb) {
  for (const glm::vec4& p : rb.planes) {
    const float sa = glm::dot(glm::vec3(p), f.seg_a) + p.w, sb = glm::dot(glm::vec3(p), f.seg_b) + p.w;
    const float sc = glm::dot(glm::vec3(p), f.sphere_center) + p.w;
    if (f.type == TS_LIGHT_LINE ? std::max(sa, sb) < -f.reach : sc < -f.sphere_radius) return false;
  }
  return true;
}
}  // namespace

TEST_CASE("lightTouchesRegion culling efficiency over a frame (informational)", "[cull]") {
  // A floor (y = 0) seen by the test camera, sky above the horizon, and 1000 lights above it.
  test::PlaneSceneParams ps;
  ps.width = kW, ps.height = kH, ps.eye = {3.0, 2.0, 10.0}, ps.target = {0.0, 0.5, 0.0};
  ps.z_near = kNear, ps.z_far = kFar, ps.plane_normal = {0.0, 1.0, 0.0};
  View v = makeView(false);
  v.g = test::makePlaneGBuffer(ps);
  REQUIRE(v.g.camera.world_to_ndc == v.cam.world_to_ndc);
  Rng rng(2024);
  LightList list;
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 pos(uni(rng, -20, 20), uni(rng, 0.2, 6), uni(rng, -70, 8));
    const double R = logUni(rng, 1.0, 8.0);
    const int t = i % 3;
    Light l = makePointLight(pos, {1, 1, 1}, 1.0, R);
    if (t == 1) l = makeSpotLight(pos, tilt(rng, {0, -1, 0}, uni(rng, 0, 1.2)), 10.0, uni(rng, 15, 60), {1, 1, 1}, 1, R * 2);
    if (t == 2) l = makeLineLight(pos, pos + unitVec(rng) * uni(rng, 0.5, 4.0), {1, 1, 1}, 1.0, R);
    list.lights.push_back(l);
  }
  FrameSetup fs;
  std::string err;
  REQUIRE(prepareFrame(v.g, list, &fs, &err));
  size_t in_frustum = 0;
  for (const auto& per_type : fs.lights) in_frustum += per_type.size();
  for (const int sw : {64, 32}) {
    const int sh = sw == 64 ? 64 : 16;
    long regions = 0, planes = 0, kept = 0, lit = 0, kept_t[3] = {0, 0, 0}, lit_t[3] = {0, 0, 0};
    for (int y0 = 0; y0 < kH; y0 += sh)
      for (int x0 = 0; x0 < kW; x0 += sw) {
        Rect q{x0, y0, std::min(x0 + sw, kW), std::min(y0 + sh, kH), kMaxGeometryDepth24, 0};
        for (int y = q.y0; y < q.y1; ++y)
          for (int x = q.x0; x < q.x1; ++x) {
            const uint32_t z = v.g.z[v.g.index(x, y)];
            if (z >= kSkyThreshold) continue;
            q.zmin = std::min(q.zmin, z >> 8), q.zmax = std::max(q.zmax, z >> 8);
          }
        if (q.zmin > q.zmax) continue;  // all sky
        ++regions;
        const RegionBounds rb = bounds(v, q);
        for (const auto& per_type : fs.lights)
          for (const FrameLight& f : per_type) {
            planes += planesOnlyKeep(f, rb);
            if (!lightTouchesRegion(f, rb)) continue;  // proven unlit (the brute-force tests)
            ++kept;
            ++kept_t[f.type];
            bool is_lit = false;
            glm::dvec3 where;
            searchLitSample(v, q, exactLight(list.lights[f.file_index], fs.camera.position), rng, 32, &is_lit, &where);
            lit += is_lit;
            lit_t[f.type] += is_lit;
          }
      }
    WARN((sw == 64 ? "tiles 64x64" : "subtiles 32x16") << ": " << regions << " non-sky regions, " << in_frustum
         << " lights in the camera frustum; per region on average planes-only keeps " << double(planes) / regions
         << ", lightTouchesRegion keeps " << double(kept) / regions << ", lit at a sample (exact, lower bound) "
         << double(lit) / regions << "; kept/lit = " << double(kept) / std::max(1L, lit)
         << ", planes-only/lit = " << double(planes) / std::max(1L, lit) << "; kept/lit point "
         << double(kept_t[0]) / std::max(1L, lit_t[0]) << ", spot " << double(kept_t[1]) / std::max(1L, lit_t[1])
         << ", line " << double(kept_t[2]) / std::max(1L, lit_t[2]));
  }
  // Cost per call (one tile's worth of lights, repeated).
  const RegionBounds rb = bounds(v, Rect{640, 384, 704, 448, depthAt(v, 10.0), depthAt(v, 14.0)});
  const auto t0 = std::chrono::steady_clock::now();
  long sink = 0, calls = 0;
  for (int rep = 0; rep < 200; ++rep)
    for (const auto& per_type : fs.lights)
      for (const FrameLight& f : per_type) sink += lightTouchesRegion(f, rb), ++calls;
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / calls;
  const auto t1 = std::chrono::steady_clock::now();
  float sink_f = 0.0f;
  for (int i = 0; i < 20000; ++i)
    sink_f += regionBounds(v.rel, kW, kH, (i % 40) * 32, (i % 45) * 16, (i % 40) * 32 + 32, (i % 45) * 16 + 16,
                           depthAt(v, 10.0), depthAt(v, 14.0) + uint32_t(i)).radius;
  const double ns_rb = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t1).count() / 20000;
  WARN("lightTouchesRegion: " << ns << " ns per call (" << sink << " kept of " << calls << "); regionBounds: "
                              << ns_rb << " ns per call (" << (sink_f > 0.0f) << ")");
}
