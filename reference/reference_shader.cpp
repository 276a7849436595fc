// reference/reference_shader.cpp — the double-precision scalar reference shader (docs/shading.md), multithreaded.
#include "reference/reference_shader.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "master_shader/shading_constants.h"
#include "reference/reference_brdf.h"
#include "reference/reference_lights.h"
#include "scene/camera.h"
#include "scene/worker_count.h"

namespace tileshade {
namespace {

using ref::PreparedLight;
using ref::Surface;

constexpr int kBlock = 16;  // culling block edge in pixels

uint8_t byteOf(uint32_t word, int i) { return uint8_t(word >> (8 * i)); }

const std::array<double, 256>& srgbTable() {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> t{};
    for (int i = 0; i < 256; ++i) t[size_t(i)] = ref::srgbToLinear(uint8_t(i));
    return t;
  }();
  return table;
}

/// §5: ambient + emission + the listed lights. Counts lit light-pixels into *lit.
glm::dvec3 shadeSurface(const Surface& s, const std::vector<PreparedLight>& lights, const uint32_t* idx,
                        size_t count, SpecularModel model, uint64_t* lit) {
  glm::dvec3 rgb = s.base;
  for (size_t k = 0; k < count; ++k) {
    const uint32_t j = idx ? idx[k] : uint32_t(k);
    if (ref::addLight(lights[j], s, model, &rgb)) ++*lit;
  }
  return rgb;
}

bool gbufferShapeOk(const GBuffer& g, std::string* err) {
  if (g.width < 0 || g.height < 0) {
    if (err) *err = "G-buffer has a negative size";
    return false;
  }
  const size_t n = g.pixelCount();
  if (g.gb0.size() != n || g.gb1.size() != n || g.gb2.size() != n || g.gb3.size() != n ||
      g.z.size() != n) {
    if (err) *err = "G-buffer channel sizes do not match width x height";
    return false;
  }
  return true;
}

struct WorkerStats {
  uint64_t lit = 0, unknown = 0, sky = 0;
};

struct RenderJob {
  const GBuffer* g;
  const CameraRelative* cam;
  const std::vector<PreparedLight>* lights;
  SpecularModel model;
  glm::dvec3 v_fallback;
  HdrImage* out;
  int blocks_x, blocks_total;
  std::atomic<int> next{0};
};

void renderBlocks(RenderJob* job, WorkerStats* st) {
  const GBuffer& g = *job->g;
  const std::vector<PreparedLight>& lights = *job->lights;
  std::vector<uint32_t> cand;
  cand.reserve(lights.size());
  std::array<glm::dvec3, kBlock * kBlock> pos;
  for (;;) {
    const int b = job->next.fetch_add(1, std::memory_order_relaxed);
    if (b >= job->blocks_total) break;
    const int x0 = (b % job->blocks_x) * kBlock, y0 = (b / job->blocks_x) * kBlock;
    const int x1 = std::min(x0 + kBlock, g.width), y1 = std::min(y0 + kBlock, g.height);
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    uint32_t stencil_or = 0;
    int geometry = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const uint32_t z = g.z[g.index(x, y)];
        if (z >= kSkyThreshold) continue;
        const glm::dvec3 p = reconstructPosition(*job->cam, x, y, g.width, g.height, z >> 8);
        pos[size_t((y - y0) * kBlock + (x - x0))] = p;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        stencil_or |= z & 0xFFu;
        ++geometry;
      }
    st->sky += uint64_t((x1 - x0) * (y1 - y0) - geometry);
    if (geometry == 0) continue;  // sky pixels stay (0, 0, 0, 0)
    // Conservative block cull: only lights whose contribution is exactly zero here are dropped.
    cand.clear();
    for (size_t j = 0; j < lights.size(); ++j) {
      const PreparedLight& l = lights[j];
      if (l.stencil_mask != 0 && (stencil_or & l.stencil_mask) == 0) continue;
      if (ref::lightMayTouchBox(l, lo, hi)) cand.push_back(uint32_t(j));
    }
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const size_t i = g.index(x, y);
        if (g.z[i] >= kSkyThreshold) continue;
        const Surface s = ref::decodeSurface(g, i, pos[size_t((y - y0) * kBlock + (x - x0))], job->v_fallback);
        if (s.material >= TS_MATERIAL_COUNT) ++st->unknown;
        const glm::dvec3 rgb = shadeSurface(s, lights, cand.data(), cand.size(), job->model, &st->lit);
        uint16_t* o = &job->out->rgba[4 * i];
        o[0] = ref::storeHalfRounded(rgb.x);
        o[1] = ref::storeHalfRounded(rgb.y);
        o[2] = ref::storeHalfRounded(rgb.z);
        o[3] = 0x3C00;  // A = 1
      }
  }
}

}  // namespace

/// The view-vector fallback: the camera's backward axis (+z of camera space) in world space.
glm::dvec3 ref::viewFallback(const Camera& camera) {
  const glm::dmat4& m = camera.world_to_camera;
  return ref::robustNormalize(glm::dvec3(m[0][2], m[1][2], m[2][2]), glm::dvec3(0.0, 0.0, 1.0));
}

/// §1 and §2: decode pixel i at camera-relative position P.
Surface ref::decodeSurface(const GBuffer& g, size_t i, const glm::dvec3& P, const glm::dvec3& v_fallback) {
  const auto& srgb = srgbTable();
  Surface s;
  s.P = P;
  s.V = ref::robustNormalize(-P, v_fallback);
  const uint32_t w0 = g.gb0[i], w1 = g.gb1[i], w2 = g.gb2[i], w3 = g.gb3[i];
  const glm::dvec3 n(ref::decodeNormalComponent(byteOf(w0, 0)), ref::decodeNormalComponent(byteOf(w0, 1)),
                     ref::decodeNormalComponent(byteOf(w0, 2)));
  s.N = ref::robustNormalize(n, s.V);
  s.power = ref::specularPower(byteOf(w0, 3) / 255.0);
  s.albedo = glm::dvec3(srgb[byteOf(w1, 0)], srgb[byteOf(w1, 1)], srgb[byteOf(w1, 2)]);
  const double f0 = byteOf(w1, 3) / 255.0;
  s.m = byteOf(w2, 2) / 255.0;
  s.material = byteOf(w2, 3);
  const bool metallic = s.material == TS_MATERIAL_METALLIC;
  s.specular = f0 > 0.0 || metallic;
  s.f0 = metallic ? s.albedo : glm::dvec3(f0);
  const glm::dvec3 E = glm::dvec3(byteOf(w3, 0) / 255.0, byteOf(w3, 1) / 255.0, byteOf(w3, 2) / 255.0) *
                       g.irradiance_scale;
  s.base = s.albedo * E;
  if (s.material == TS_MATERIAL_EMISSIVE) s.base += s.albedo * s.m * TS_EMISSIVE_SCALE;
  s.stencil = uint8_t(g.z[i] & 0xFFu);
  return s;
}

bool renderReference(const GBuffer& gbuffer, const LightList& lights, const ReferenceOptions& options,
                     HdrImage* out, ReferenceStats* stats, std::string* err) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string local_err;
  if (!err) err = &local_err;
  if (!gbufferShapeOk(gbuffer, err)) return false;
  CameraRelative cam;
  if (!makeCameraRelative(gbuffer.camera, &cam, err)) return false;
  const std::vector<PreparedLight> prepared = ref::prepareLights(lights, cam.position);
  out->resize(gbuffer.width, gbuffer.height);

  RenderJob job;
  job.g = &gbuffer;
  job.cam = &cam;
  job.lights = &prepared;
  job.model = options.specular;
  job.v_fallback = ref::viewFallback(gbuffer.camera);
  job.out = out;
  job.blocks_x = (gbuffer.width + kBlock - 1) / kBlock;
  job.blocks_total = job.blocks_x * ((gbuffer.height + kBlock - 1) / kBlock);

  const int workers = std::min(workerCount(options.workers), std::max(1, job.blocks_total));
  std::vector<WorkerStats> ws(static_cast<size_t>(workers));
  if (workers == 1) {
    renderBlocks(&job, &ws[0]);
  } else {
    std::vector<std::thread> threads;
    threads.reserve(size_t(workers));
    for (int w = 0; w < workers; ++w) threads.emplace_back(renderBlocks, &job, &ws[size_t(w)]);
    for (std::thread& t : threads) t.join();
  }
  if (stats) {
    *stats = ReferenceStats{};
    for (const WorkerStats& w : ws) {
      stats->lit_light_pixels += w.lit;
      stats->unknown_material_pixels += w.unknown;
      stats->sky_pixels += w.sky;
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return true;
}

ReferencePixel shadeReferencePixel(const GBuffer& gbuffer, const LightList& lights, int x, int y,
                                   const ReferenceOptions& options) {
  ReferencePixel result;
  if (x < 0 || y < 0 || x >= gbuffer.width || y >= gbuffer.height || !gbufferShapeOk(gbuffer, nullptr))
    return result;
  CameraRelative cam;
  std::string err;
  if (!makeCameraRelative(gbuffer.camera, &cam, &err)) return result;
  const size_t i = gbuffer.index(x, y);
  const uint32_t z = gbuffer.z[i];
  if (z >= kSkyThreshold) return result;
  const std::vector<PreparedLight> prepared = ref::prepareLights(lights, cam.position);
  const glm::dvec3 P = reconstructPosition(cam, x, y, gbuffer.width, gbuffer.height, z >> 8);
  const Surface s = ref::decodeSurface(gbuffer, i, P, ref::viewFallback(gbuffer.camera));
  uint64_t lit = 0;
  result.rgb = shadeSurface(s, prepared, nullptr, prepared.size(), options.specular, &lit);
  result.lit = true;
  return result;
}

}  // namespace tileshade
