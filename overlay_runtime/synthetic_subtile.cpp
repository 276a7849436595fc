// overlay_runtime/synthetic_subtile.cpp — subtiles of exactly one key's features, and guarded
// direct kernel calls on them.
#include "overlay_runtime/synthetic_subtile.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "overlay_runtime/frame_setup.h"
#include "scene/camera.h"

namespace tileshade {

SyntheticSubtile makeSyntheticSubtile(PermutationKey key, uint32_t variant) {
  SyntheticSubtile st;
  const Camera cam = makePerspectiveCamera({0, 1.5, 6}, {0, 1, 0}, {0, 1, 0}, 50.0, 1.0, 0.1, 100.0);
  CameraRelative rel;
  std::string err;
  makeCameraRelative(cam, &rel, &err);  // a fixed, valid camera
  st.frame = makeFrameConstants(rel, 64, 64, 0.5);
  glm::dvec3 origin(0.0);
  makeTileOrigin(rel, 64, 64, 16.0, 8.0, 0xF00000u, &st.origin, &origin);  // lights and planes relative to it
  st.tables = makeUnpackTables();
  std::vector<int> ids;
  if (key.has(Feature::MatStandard)) ids.insert(ids.end(), {0, 9});
  if (key.has(Feature::MatMetallic)) ids.push_back(1);
  if (key.has(Feature::MatSkin)) ids.push_back(2);
  if (key.has(Feature::MatTranslucent)) ids.push_back(3);
  if (key.has(Feature::MatFoliage)) ids.push_back(4);
  if (key.has(Feature::MatEmissive)) ids.push_back(5);
  const bool any_material = !ids.empty();
  if (!any_material) ids.push_back(0);
  const uint32_t v = variant;
  for (auto& p : st.planes) p.assign(TS_TILE_SIZE * TS_TILE_SIZE, 0);
  std::vector<glm::dvec3> positions;
  for (uint32_t y = 0; y < TS_SUBTILE_H; ++y)
    for (uint32_t x = 0; x < TS_SUBTILE_W; ++x) {
      const uint32_t i = y * TS_SUBTILE_W + x, at = y * TS_TILE_SIZE + x, iv = i + v * 17u;
      const uint32_t depth = 0xF00000u + (x * 977u + y * 131u + v * 4099u) % 0x20000u;
      positions.push_back(reconstructPosition(rel, int(x), int(y), 64, 64, depth));
      const uint32_t stencil = 1u << (i % 3);
      const bool sky = !any_material || (key.has(Feature::Sky) && i % 7 == 3);
      st.planes[TS_GBZ][at] = sky ? kSkyThreshold | stencil : depth << 8 | stencil;
      const uint32_t id = uint32_t(ids[i % ids.size()]);
      const uint32_t f0 = key.has(Feature::SpecularAlbedo) && id != 1 ? (iv * 37u) % 200u + (i % 5 ? 20u : 0u) : 0u;
      st.planes[TS_GB0][at] = (110u + iv % 30u) | (100u + (iv * 7u) % 40u) << 8 | (200u + iv % 50u) << 16 | ((iv * 13u) % 256u) << 24;
      st.planes[TS_GB1][at] = (60u + iv % 150u) | (90u + iv % 120u) << 8 | (40u + iv % 200u) << 16 | f0 << 24;
      st.planes[TS_GB2][at] = (iv % 256u) | 0u << 8 | ((iv * 29u) % 256u) << 16 | id << 24;
      st.planes[TS_GB3][at] = (iv % 60u) | (iv % 70u) << 8 | (iv % 80u) << 16;
    }
  const bool diff = key.has(Feature::DiffuseOnlyLights), spec = key.has(Feature::SpecularLights);
  const Feature types[3] = {Feature::LightPoint, Feature::LightSpot, Feature::LightLine};
  const glm::dvec3 centre = positions[8 * TS_SUBTILE_W + 16];
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    if (!key.has(types[t])) continue;
    for (int n = 0; n < 4; ++n) {
      ts_Light L{};
      const glm::dvec3 p = positions[size_t((n * 131 + 40 + int(v) * 57) % TS_SUBTILE_PIXELS)] +
                           glm::dvec3(0.3 * n - 0.4, 0.6, 0.8);
      for (int c = 0; c < 3; ++c) {
        L.pos[c] = float(p[c] - origin[c]);
        L.color[c] = float(1.0 + 0.5 * c + n);
      }
      const double R = 4.0;
      L.threshold = float(-1.0 / (0.01 + R * R));
      L.cull_dist2 = float(R * R * 1.01);
      const bool diffuse_only = diff && (!spec || n % 2 == 1);
      uint32_t flags = diffuse_only ? TS_LIGHT_FLAG_DIFFUSE_ONLY : 0u;
      if (key.has(Feature::StencilMask) && n == 1) flags |= 1u << TS_LIGHT_STENCIL_SHIFT;
      if (key.has(Feature::ClipPlanes) && n == 2) {
        flags |= 1u << TS_LIGHT_PLANES_SHIFT;
        L.plane_base = uint32_t(st.planes4.size());
        st.planes4.push_back({1.0f, 0.0f, 0.0f, float(origin.x - centre.x)});  // cuts the subtile in half
      }
      L.flags = flags;
      if (t == TS_LIGHT_SPOT) {
        const glm::dvec3 d = glm::normalize(centre - p);
        for (int c = 0; c < 3; ++c) L.axis[c] = float(d[c]);
        L.spot_scale = float(1.0 / (std::cos(glm::radians(10.0)) - std::cos(glm::radians(35.0))));
        L.spot_offset = float(-std::cos(glm::radians(35.0)) * L.spot_scale);
      } else if (t == TS_LIGHT_LINE) {
        L.axis[0] = 2.0f;
        L.axis[2] = -0.5f;
        L.line_inv_len2 = 1.0f / (4.0f + 0.25f);
      }
      st.lists[t].push_back(uint16_t(st.lights[t].size()));
      st.lights[t].push_back(L);
    }
  }
  if (st.planes4.empty()) st.planes4.push_back({0, 0, 0, 0});
  return st;
}

namespace {

constexpr size_t kGuardBytes = 4096;
constexpr uint8_t kGuardByte = 0xA5;

/// A buffer of `bytes` between two guard bands of a known pattern.
struct Guarded {
  std::vector<uint8_t> storage;
  explicit Guarded(size_t bytes, uint8_t fill) : storage(bytes + 2 * kGuardBytes, kGuardByte) {
    std::memset(storage.data() + kGuardBytes, fill, bytes);
  }
  uint8_t* data() { return storage.data() + kGuardBytes; }
  bool guardsIntact() const {
    const size_t n = storage.size();
    for (size_t i = 0; i < kGuardBytes; ++i)
      if (storage[i] != kGuardByte || storage[n - 1 - i] != kGuardByte) return false;
    return true;
  }
};

}  // namespace

SyntheticSubtile makeLightLoopSubtile(PermutationKey key, uint32_t n) {
  SyntheticSubtile st = makeSyntheticSubtile(key, 0);
  ts_Light one = st.lights[TS_LIGHT_POINT].at(0);
  one.threshold = 0.0f;                                // att = 1 / (bias + d2) > 0 at every pixel
  one.cull_dist2 = std::numeric_limits<float>::max();  // never skipped by the range test
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) st.lights[t].clear(), st.lists[t].clear();
  st.lights[TS_LIGHT_POINT].assign(n, one);
  for (uint32_t i = 0; i < n; ++i) st.lists[TS_LIGHT_POINT].push_back(uint16_t(i));
  return st;
}

ts_SubtileJob syntheticSubtileJob(const SyntheticSubtile& st) {
  ts_SubtileJob job{};
  for (int p = 0; p < TS_GBUFFER_PLANES; ++p) job.gbuffer[p] = st.planes[p].data();
  job.row_stride = TS_TILE_SIZE;
  job.options = TS_OPT_ALL;
  for (int t = 0; t < TS_LIGHT_TYPES; ++t) {
    job.lights[t] = st.lights[t].data();
    job.list[t] = st.lists[t].data();
    job.count[t] = uint32_t(st.lights[t].size());
  }
  job.pass = TS_PASS_FIRST | TS_PASS_LAST;
  job.planes = reinterpret_cast<const float(*)[4]>(st.planes4.data());
  job.frame = &st.frame;
  job.origin = &st.origin;
  job.tables = &st.tables;
  job.out_stride = TS_TILE_SIZE;
  return job;
}

KernelRun runOnSyntheticSubtile(ts_KernelEntry entry, const SyntheticSubtile& st) {
  const size_t out_words = TS_TILE_SIZE * TS_SUBTILE_H * 4;
  Guarded out(out_words * sizeof(uint16_t), 0xFF), accum(3 * TS_SUBTILE_PIXELS * sizeof(float), 0),
      counters(sizeof(ts_KernelCounters), 0);
  ts_SubtileJob job = syntheticSubtileJob(st);
  job.accum = reinterpret_cast<float*>(accum.data());
  job.out_rgba = reinterpret_cast<uint16_t*>(out.data());
  job.counters = reinterpret_cast<ts_KernelCounters*>(counters.data());
  entry(&job);
  KernelRun run;
  run.rgba.resize(out_words);
  std::memcpy(run.rgba.data(), out.data(), out_words * sizeof(uint16_t));
  std::memcpy(&run.counters, counters.data(), sizeof(ts_KernelCounters));
  run.wrote_outside = !out.guardsIntact() || !accum.guardsIntact() || !counters.guardsIntact();
  return run;
}

}  // namespace tileshade
