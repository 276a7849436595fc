// tests/test_camera.cpp — depth encoding, position reconstruction and camera validation (scene/camera.h).
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "scene/camera.h"
#include "tests/support/synthetic_scene.h"

using namespace tileshade;
using namespace tileshade::test;

TEST_CASE("camera reconstructPosition inverts encodeDepth24 within depth quantisation", "[camera]") {
  const double zn = 0.1, zf = 100.0;
  const int W = 64, H = 40;
  const Camera cam = makePerspectiveCamera({1.0, 2.0, 3.0}, {0.0, 0.5, -4.0}, {0, 1, 0}, 60.0, double(W) / H, zn, zf);
  CameraRelative rel;
  std::string err;
  REQUIRE(makeCameraRelative(cam, &rel, &err));
  const glm::dvec3 eye(1.0, 2.0, 3.0);
  CHECK(glm::length(rel.position - eye) < 1e-12);
  const glm::dvec3 forward = glm::normalize(glm::dvec3(0.0, 0.5, -4.0) - eye);
  int checked = 0;
  for (int y = 0; y < H; y += 3)
    for (int x = 0; x < W; x += 5)
      for (const double view_depth : {0.2, 1.0, 7.5, 40.0, 95.0}) {
        const Ray ray = pixelRay(cam, x, y, W, H);
        const glm::dvec3 world = ray.origin + ray.dir * (view_depth / glm::dot(ray.dir, forward));
        const uint32_t d24 = encodeDepth24(cam.world_to_ndc, world);
        const glm::dvec3 got = reconstructPosition(rel, x, y, W, H, d24) + rel.position;
        // D3D [0,1] perspective: z_ndc = f/(f-n) (1 - n/z), so dz/dz_ndc = z^2 (f-n)/(f n). Half a
        // depth step (0.5 / (2^24-1)) moves the point along the ray by that times |P - eye| / z.
        const double dz = 0.5 / 16777215.0 * view_depth * view_depth * (zf - zn) / (zf * zn);
        const double bound = dz * glm::length(world - eye) / view_depth * 1.01 + 1e-9;
        INFO("pixel " << x << "," << y << " depth " << view_depth);
        REQUIRE(glm::length(got - world) <= bound);
        ++checked;
      }
  CHECK(checked > 100);
}

TEST_CASE("camera far from the origin reconstructs the same camera-relative positions", "[camera]") {
  const int W = 48, H = 32;
  const glm::dvec3 eye(0.5, 1.0, 4.0), target(0.0, 0.0, -1.0), shift(1e5, -1e5, 1e5);
  const Camera near_cam = makePerspectiveCamera(eye, target, {0, 1, 0}, 70.0, 1.5, 0.1, 200.0);
  const Camera far_cam = makePerspectiveCamera(eye + shift, target + shift, {0, 1, 0}, 70.0, 1.5, 0.1, 200.0);
  CameraRelative a, b;
  std::string err;
  REQUIRE(makeCameraRelative(near_cam, &a, &err));
  REQUIRE(makeCameraRelative(far_cam, &b, &err));
  CHECK(glm::length(b.position - (eye + shift)) < 1e-9);
  double worst = 0;
  for (int y = 0; y < H; y += 2)
    for (int x = 0; x < W; x += 3)
      for (const uint32_t d24 : {1000000u, 12000000u, 16000000u, 16777000u}) {
        const glm::dvec3 pa = reconstructPosition(a, x, y, W, H, d24);
        const glm::dvec3 pb = reconstructPosition(b, x, y, W, H, d24);
        worst = std::fmax(worst, glm::length(pa - pb) / std::fmax(1.0, glm::length(pa)));
      }
  // Double rounding of matrices holding 1e5 offsets: ~1e5 * 2^-52 ~ 2e-11 per element, amplified by
  // the perspective divide; far below anything fp16 or float can see.
  CHECK(worst < 1e-7);
}

TEST_CASE("camera makeCameraRelative rejects singular or non-finite matrices", "[camera]") {
  const Camera good = makePerspectiveCamera({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 60.0, 1.0, 0.1, 100.0);
  CameraRelative rel;
  std::string err;
  REQUIRE(makeCameraRelative(good, &rel, &err));
  Camera singular = good;
  singular.world_to_ndc[2] = glm::dvec4(0.0);  // a zero column
  err.clear();
  CHECK_FALSE(makeCameraRelative(singular, &rel, &err));
  CHECK_FALSE(err.empty());
  Camera zero_view = good;
  zero_view.world_to_camera = glm::dmat4(0.0);
  err.clear();
  CHECK_FALSE(makeCameraRelative(zero_view, &rel, &err));
  CHECK_FALSE(err.empty());
  Camera nan_cam = good;
  nan_cam.world_to_ndc[1][1] = std::numeric_limits<double>::quiet_NaN();
  err.clear();
  CHECK_FALSE(makeCameraRelative(nan_cam, &rel, &err));
  CHECK_FALSE(err.empty());
}

TEST_CASE("camera encodeDepth24 never produces sky for geometry", "[camera]") {
  const Camera cam = makePerspectiveCamera({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 60.0, 1.0, 0.1, 100.0);
  CHECK(encodeDepth24(cam.world_to_ndc, {0.0, 0.0, -1e6}) == kMaxGeometryDepth24);  // beyond far
  CHECK(encodeDepth24(cam.world_to_ndc, {0.0, 0.0, 4.95}) == 0u);                  // before near
  CHECK(packZ(kMaxGeometryDepth24, 0xFF) < kSkyThreshold);
}
