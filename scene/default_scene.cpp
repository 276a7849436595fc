// scene/default_scene.cpp — the built-in night street: camera, per-pixel ray casting, threads, lights.
#include "scene/default_scene.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "scene/camera.h"
#include "scene/default_scene_internal.h"
#include "scene/worker_count.h"

namespace tileshade {

namespace {

constexpr double kFovDeg = 60.0;
constexpr double kNear = 0.15;
constexpr double kFar = 300.0;
constexpr double kIrradianceScale = 0.25;
const glm::dvec3 kEye(1.4, 1.7, 8.0);
const glm::dvec3 kTarget(-0.3, 7.2, -30.0);

struct RowContext {
  const dscene::ShadeContext* shade;
  const dscene::Bvh* bvh;
  glm::dmat3 cam_to_world;
  double tan_half, aspect;
  GBuffer* gb;
};

void shadeRow(const RowContext& c, int y) {
  GBuffer& gb = *c.gb;
  const double ny = 1.0 - 2.0 * (y + 0.5) / gb.height;
  for (int x = 0; x < gb.width; ++x) {
    const double nx = 2.0 * (x + 0.5) / gb.width - 1.0;
    const dscene::Ray ray = dscene::makeRay(
        kEye, glm::normalize(c.cam_to_world * glm::dvec3(nx * c.tan_half * c.aspect, ny * c.tan_half, -1.0)));
    const size_t i = gb.index(x, y);
    dscene::Hit hit;
    if (!c.bvh->intersect(ray, 0.0, kFar, &hit)) {
      gb.setSkyPixel(i);
      continue;
    }
    const dscene::PixelWords w = dscene::shadeHit(*c.shade, ray, hit);
    const uint32_t depth = encodeDepth24(gb.camera.world_to_ndc, ray.o + hit.t * ray.d);
    gb.gb0[i] = w.gb0;
    gb.gb1[i] = w.gb1;
    gb.gb2[i] = w.gb2;
    gb.gb3[i] = w.gb3;
    gb.z[i] = depth << 8 | (w.z & 0xFFu);
  }
}

}  // namespace

Scene makeDefaultScene(const DefaultSceneParams& params) {
  Scene scene;
  GBuffer& gb = scene.gbuffer;
  gb.width = std::max(0, params.width);
  gb.height = std::max(0, params.height);
  for (auto* channel : {&gb.gb0, &gb.gb1, &gb.gb2, &gb.gb3, &gb.z}) channel->assign(gb.pixelCount(), 0u);
  const double aspect = gb.width > 0 && gb.height > 0 ? double(gb.width) / double(gb.height) : 1.0;
  gb.camera = makePerspectiveCamera(kEye, kTarget, glm::dvec3(0, 1, 0), kFovDeg, aspect, kNear, kFar);
  gb.irradiance_scale = kIrradianceScale;

  const dscene::Layout layout = dscene::buildLayout(params.seed);
  dscene::Bvh bvh;
  bvh.build(&layout.prims, &layout.facades);
  const dscene::ShadeContext shade{&layout, &bvh, params.seed, kIrradianceScale};
  RowContext rows{&shade, &bvh, glm::transpose(glm::dmat3(gb.camera.world_to_camera)),
                  std::tan(glm::radians(kFovDeg) * 0.5), aspect, &gb};

  // Rows are independent; threads take them by atomic increment, so the bytes never depend on
  // which thread shaded which row.
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int y = next.fetch_add(1); y < gb.height; y = next.fetch_add(1)) shadeRow(rows, y);
  };
  const int threads = std::min(workerCount(0), std::max(1, gb.height));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();

  scene.lights = dscene::placeLights(layout, params.num_lights, params.seed, kEye);
  return scene;
}

}  // namespace tileshade
