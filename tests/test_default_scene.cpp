// tests/test_default_scene.cpp — the built-in night street: determinism, contents, lights, sizes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "scene/camera.h"
#include "scene/default_scene.h"

using namespace tileshade;

namespace {

/// The 1280x720 default scene, generated once for the tests that only read it.
const Scene& hdScene() {
  static const Scene scene = makeDefaultScene(DefaultSceneParams{});
  return scene;
}

Scene smallScene(int num_lights, uint64_t seed = 1, int w = 8, int h = 8) {
  DefaultSceneParams p;
  p.width = w;
  p.height = h;
  p.num_lights = num_lights;
  p.seed = seed;
  return makeDefaultScene(p);
}

bool isSky(uint32_t z) { return z >= kSkyThreshold; }
int materialId(uint32_t gb2) { return int(gb2 >> 24); }

/// Every field of a light, flattened, so two lists can be compared exactly.
std::vector<double> lightFields(const LightList& list) {
  std::vector<double> f;
  for (const Light& l : list.lights) {
    f.push_back(double(l.type));
    for (const glm::dvec3& v : {l.position, l.end, l.direction, l.color}) f.insert(f.end(), {v.x, v.y, v.z});
    f.insert(f.end(), {l.inner_angle_deg, l.outer_angle_deg, l.intensity, l.radius, double(l.diffuse_only),
                       double(l.num_clip_planes), double(l.stencil_mask)});
    for (int k = 0; k < l.num_clip_planes; ++k)
      f.insert(f.end(), {l.clip_planes[k].x, l.clip_planes[k].y, l.clip_planes[k].z, l.clip_planes[k].w});
  }
  return f;
}

bool finite3(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

TEST_CASE("default scene is byte-identical for the same seed", "[scene]") {
  const Scene a = smallScene(1024, 7, 160, 90), b = smallScene(1024, 7, 160, 90);
  CHECK(a.gbuffer.gb0 == b.gbuffer.gb0);
  CHECK(a.gbuffer.gb1 == b.gbuffer.gb1);
  CHECK(a.gbuffer.gb2 == b.gbuffer.gb2);
  CHECK(a.gbuffer.gb3 == b.gbuffer.gb3);
  CHECK(a.gbuffer.z == b.gbuffer.z);
  CHECK(a.gbuffer.irradiance_scale == b.gbuffer.irradiance_scale);
  CHECK(lightFields(a.lights) == lightFields(b.lights));
}

TEST_CASE("default scene lights differ between seeds", "[scene]") {
  const Scene a = smallScene(1024, 1), b = smallScene(1024, 2);
  REQUIRE(a.lights.lights.size() == b.lights.lights.size());
  CHECK(lightFields(a.lights) != lightFields(b.lights));
}

TEST_CASE("default scene shows all six material ids at 1280x720", "[scene]") {
  const GBuffer& g = hdScene().gbuffer;
  REQUIRE(g.width == 1280);
  REQUIRE(g.height == 720);
  int64_t count[6] = {};
  for (size_t i = 0; i < g.pixelCount(); ++i) {
    if (isSky(g.z[i])) continue;
    const int m = materialId(g.gb2[i]);
    REQUIRE(m < 6);
    ++count[m];
  }
  for (int m = 0; m < 6; ++m) {
    INFO("material " << m << " pixels " << count[m]);
    CHECK(count[m] >= 100);
  }
}

TEST_CASE("default scene sky sits above a ragged roofline", "[scene]") {
  const GBuffer& g = hdScene().gbuffer;
  int64_t sky = 0, sky_in_lower_third = 0;
  int clean_columns = 0;  // sky from row 0 down to the roof, none below
  std::set<int> roof_rows;
  for (int x = 0; x < g.width; ++x) {
    int run = 0;
    while (run < g.height && isSky(g.z[g.index(x, run)])) ++run;
    bool below = false;
    for (int y = 0; y < g.height; ++y) {
      const bool s = isSky(g.z[g.index(x, y)]);
      sky += s;
      if (s && y >= 2 * g.height / 3) ++sky_in_lower_third;  // below the horizon: street and walls
      if (s && y >= run) below = true;
    }
    if (run > 0 && !below) {
      ++clean_columns;
      roof_rows.insert(run / 8);
    }
  }
  const double share = double(sky) / double(g.pixelCount());
  INFO("sky share " << share << ", clean columns " << clean_columns);
  CHECK(share > 0.08);
  CHECK(share < 0.4);
  CHECK(sky_in_lower_third == 0);
  CHECK(clean_columns > g.width / 10);
  CHECK(roof_rows.size() >= 5);  // the roofline is not one straight edge
}

TEST_CASE("default scene light count equals the request", "[scene]") {
  for (int n : {0, 1, 7, 1024, 3000}) {
    INFO("num_lights " << n);
    CHECK(smallScene(n).lights.lights.size() == size_t(n));
  }
}

TEST_CASE("default scene uses point, spot and line lights", "[scene]") {
  int types[3] = {};
  for (const Light& l : hdScene().lights.lights) ++types[int(l.type)];
  CHECK(types[int(LightType::Point)] > 0);
  CHECK(types[int(LightType::Spot)] > 0);
  CHECK(types[int(LightType::Line)] > 0);
}

TEST_CASE("default scene has a diffuse-only share between 15 and 40 percent", "[scene]") {
  const auto& lights = hdScene().lights.lights;
  REQUIRE(lights.size() == 1024);
  int diffuse_only = 0;
  for (const Light& l : lights) diffuse_only += l.diffuse_only ? 1 : 0;
  const double share = double(diffuse_only) / double(lights.size());
  INFO("diffuse-only share " << share);
  CHECK(share >= 0.15);
  CHECK(share <= 0.40);
}

TEST_CASE("default scene has lights with clip planes and with stencil masks", "[scene]") {
  int clipped = 0, masked = 0;
  for (const Light& l : hdScene().lights.lights) {
    clipped += l.num_clip_planes > 0 ? 1 : 0;
    masked += l.stencil_mask != 0 ? 1 : 0;
  }
  CHECK(clipped >= 10);
  CHECK(masked >= 10);
}

TEST_CASE("default scene lights are all valid", "[scene]") {
  for (int n : {7, 1024, 3000}) {
    const Scene s = smallScene(n, 3);
    for (size_t i = 0; i < s.lights.lights.size(); ++i) {
      const Light& l = s.lights.lights[i];
      INFO("num_lights " << n << " light " << i);
      REQUIRE(finite3(l.position));
      REQUIRE(finite3(l.color));
      REQUIRE(std::isfinite(l.intensity));
      REQUIRE(std::isfinite(l.radius));
      CHECK(l.radius > 0.0);
      CHECK(l.radius <= kMaxLightRadius);
      CHECK(l.intensity >= 0.0);
      CHECK(l.intensity <= kMaxLightIntensity);
      CHECK((l.color.r >= 0 && l.color.g >= 0 && l.color.b >= 0));
      CHECK(glm::length(l.position) < kMaxCoordinate);
      if (l.type == LightType::Line) {
        REQUIRE(finite3(l.end));
        CHECK(glm::length(l.end - l.position) > 0.0);
      }
      if (l.type == LightType::Spot) {
        REQUIRE(finite3(l.direction));
        CHECK(std::fabs(glm::length(l.direction) - 1.0) < 1e-12);
        CHECK(l.inner_angle_deg >= 0.0);
        CHECK(l.inner_angle_deg <= l.outer_angle_deg);
        CHECK(l.outer_angle_deg < 90.0);
      }
      CHECK(l.num_clip_planes >= 0);
      CHECK(l.num_clip_planes <= kMaxClipPlanes);
      for (int k = 0; k < l.num_clip_planes; ++k) {
        const glm::dvec4 p = l.clip_planes[k];
        CHECK((std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w)));
        CHECK(glm::length(glm::dvec3(p)) > 0.5);
      }
    }
  }
}

TEST_CASE("default scene geometry depth stays below the sky value", "[scene]") {
  const GBuffer& g = hdScene().gbuffer;
  int64_t geometry = 0;
  for (size_t i = 0; i < g.pixelCount(); ++i) {
    if (isSky(g.z[i])) {
      REQUIRE(g.z[i] == kSkyThreshold);  // sky is written as exactly 0xFFFFFF00 (stencil 0)
      continue;
    }
    REQUIRE((g.z[i] >> 8) < 0xFFFFFFu);
    ++geometry;
  }
  CHECK(geometry > int64_t(g.pixelCount() / 2));
}

TEST_CASE("default scene depth reconstructs the street under the camera", "[scene]") {
  const GBuffer& g = hdScene().gbuffer;
  REQUIRE(g.irradiance_scale > 0.0);
  CameraRelative cam;
  std::string err;
  REQUIRE(makeCameraRelative(g.camera, &cam, &err));
  const int x = g.width / 2, y = g.height - 1;
  const uint32_t z = g.z[g.index(x, y)];
  REQUIRE(!isSky(z));
  const glm::dvec3 p = reconstructPosition(cam, x, y, g.width, g.height, z >> 8) + cam.position;
  CHECK(std::fabs(p.y) < 0.1);                  // on the cobbles
  CHECK(cam.position.y > 1.2);                  // at about head height
  CHECK(cam.position.y < 2.2);
  CHECK(glm::length(p - cam.position) < 10.0);  // close to the viewer
}

TEST_CASE("default scene generates odd sizes with the right channel sizes", "[scene]") {
  for (auto [w, h] : {std::pair{1, 1}, std::pair{37, 23}, std::pair{1000, 563}}) {
    INFO(w << "x" << h);
    const Scene s = smallScene(64, 1, w, h);
    const GBuffer& g = s.gbuffer;
    CHECK(g.width == w);
    CHECK(g.height == h);
    const size_t n = size_t(w) * size_t(h);
    CHECK(g.gb0.size() == n);
    CHECK(g.gb1.size() == n);
    CHECK(g.gb2.size() == n);
    CHECK(g.gb3.size() == n);
    CHECK(g.z.size() == n);
    CameraRelative cam;
    std::string err;
    CHECK(makeCameraRelative(g.camera, &cam, &err));
    CHECK(s.lights.lights.size() == 64);
  }
}

TEST_CASE("default scene ground normals vary within subtiles", "[scene]") {
  const GBuffer& g = hdScene().gbuffer;
  const uint32_t kGroundBit = 1u << 2;
  int ground_subtiles = 0, flat = 0;
  for (int sy = 0; sy + 16 <= g.height; sy += 16)
    for (int sx = 0; sx + 32 <= g.width; sx += 32) {
      bool all_ground = true;
      std::set<uint32_t> normals;
      for (int y = sy; y < sy + 16 && all_ground; ++y)
        for (int x = sx; x < sx + 32; ++x) {
          const size_t i = g.index(x, y);
          if (isSky(g.z[i]) || !(g.z[i] & kGroundBit)) { all_ground = false; break; }
          normals.insert(g.gb0[i] & 0xFFFFFFu);
        }
      if (!all_ground) continue;
      ++ground_subtiles;
      if (normals.size() < 16) ++flat;  // a trivially flat (or nearly flat) normal cone
    }
  CHECK(ground_subtiles >= 20);
  CHECK(flat == 0);
}

TEST_CASE("default scene has subtiles with and without specular", "[scene]") {
  const GBuffer& g = hdScene().gbuffer;
  int no_spec = 0, spec = 0;
  for (int sy = 0; sy + 16 <= g.height; sy += 16)
    for (int sx = 0; sx + 32 <= g.width; sx += 32) {
      bool any_geometry = false, any_spec = false;
      for (int y = sy; y < sy + 16; ++y)
        for (int x = sx; x < sx + 32; ++x) {
          const size_t i = g.index(x, y);
          if (isSky(g.z[i])) continue;
          any_geometry = true;
          if ((g.gb1[i] >> 24) > 0 || materialId(g.gb2[i]) == 1) any_spec = true;
        }
      if (!any_geometry) continue;
      (any_spec ? spec : no_spec) += 1;
    }
  INFO("subtiles with specular " << spec << ", without " << no_spec);
  CHECK(no_spec >= 10);
  CHECK(spec >= 10);
}
