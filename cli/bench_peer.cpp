// cli/bench_peer.cpp — the peer row: plain float C++ tiled deferred shading (compiled -O3
// -march=native, cli/CMakeLists.txt), the straightforward loop the tile pipeline is measured against.
#include "cli/bench_peer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "master_shader/shading_constants.h"
#include "overlay_runtime/frame_setup.h"
#include "reference/reference_brdf.h"
#include "reference/reference_lights.h"
#include "scene/camera.h"
#include "scene/worker_count.h"

namespace tileshade::cli {

namespace {

constexpr int kTile = 16;

struct PeerLight {
  LightType type = LightType::Point;
  glm::vec3 position{0.0f}, ab{0.0f}, axis{0.0f}, radiance{0.0f};
  float ab2 = 0, threshold = 0, spot_scale = 0, spot_offset = 0;
  bool diffuse_only = false;
  uint8_t stencil = 0;
  int num_planes = 0;
  glm::vec4 planes[kMaxClipPlanes];
  glm::vec3 box_min{0.0f}, box_max{0.0f}, center{0.0f};
  float radius = 0;
};

struct PeerSurface {
  glm::vec3 P, V, N, albedo, f0;
  float power = 2, m = 0;
  uint8_t material = 0, stencil = 0;
  bool specular = false;
};

float saturate(float x) { return std::min(std::max(x, 0.0f), 1.0f); }

glm::vec3 diffuse(const PeerSurface& s, const glm::vec3& L) {
  const float nl = glm::dot(s.N, L);
  switch (s.material) {
    case TS_MATERIAL_METALLIC: return glm::vec3(0.0f);
    case TS_MATERIAL_SKIN: {
      const float w = s.m * float(TS_SKIN_MAX_WRAP);
      const float q = saturate((nl + w) / (1.0f + w));
      const float W = float(TS_SKIN_SCATTER_WIDTH);
      const float t0 = saturate(q / W), t1 = saturate((q - 2.0f * W) / -W);
      const float scatter = t0 * t0 * (3.0f - 2.0f * t0) * (t1 * t1 * (3.0f - 2.0f * t1));
      return s.albedo * (q / (1.0f + w)) +
             glm::vec3(TS_SKIN_SCATTER_R, TS_SKIN_SCATTER_G, TS_SKIN_SCATTER_B) * scatter;
    }
    case TS_MATERIAL_TRANSLUCENT: {
      const float y = saturate(glm::dot(s.V, -(L + s.N * float(TS_TRANSLUCENT_DISTORTION))));
      return s.albedo * saturate(nl) + s.albedo * ((y * y * y * y + float(TS_TRANSLUCENT_AMBIENT)) * s.m);
    }
    case TS_MATERIAL_FOLIAGE: return s.albedo * (saturate(nl) + s.m * saturate(-nl));
    default: return s.albedo * saturate(nl);
  }
}

bool addLight(const PeerLight& l, const PeerSurface& s, glm::vec3* rgb) {
  if (l.stencil != 0 && (s.stencil & l.stencil) == 0) return false;
  for (int i = 0; i < l.num_planes; ++i)
    if (!(glm::dot(glm::vec3(l.planes[i]), s.P) + l.planes[i].w >= 0.0f)) return false;
  glm::vec3 lv = l.position - s.P;
  if (l.type == LightType::Line) {
    const float t = l.ab2 < float(TS_LINE_MIN_LENGTH2) ? 0.0f : saturate(glm::dot(s.P - l.position, l.ab) / l.ab2);
    lv = l.position + t * l.ab - s.P;
  }
  const float d2 = glm::dot(lv, lv);
  float att = std::max(0.0f, 1.0f / (float(TS_ATT_BIAS) + d2) + l.threshold);
  if (!(att > 0.0f)) return false;
  const glm::vec3 L = d2 < float(TS_MIN_LIGHT_DIST2) ? s.N : lv / std::sqrt(d2);
  if (l.type == LightType::Spot) {
    const float shape = saturate(glm::dot(l.axis, -L) * l.spot_scale + l.spot_offset);
    att *= shape * shape;
    if (!(att > 0.0f)) return false;
  }
  const glm::vec3 Li = l.radiance * att;
  glm::vec3 c = diffuse(s, L) * Li;
  if (!l.diffuse_only && s.specular) {
    const glm::vec3 hv = L + s.V;
    const float h2 = glm::dot(hv, hv);
    if (h2 >= float(TS_MIN_HALF_LEN2)) {
      const glm::vec3 H = hv / std::sqrt(h2);
      const float x = saturate(glm::dot(s.N, H)), vh = saturate(glm::dot(s.V, H));
      const float a = 1.0f - vh, a5 = a * a * a * a * a;
      const glm::vec3 F = s.f0 + (glm::vec3(1.0f) - s.f0) * a5;
      const float lobe = x > 0.0f ? std::pow(x, s.power) : 0.0f;
      const float norm = (s.power + float(TS_SPEC_NORM_OFFSET)) / float(TS_SPEC_NORM_DIVISOR);
      c += F * (norm * lobe * saturate(glm::dot(s.N, L))) * Li;
    }
  }
  *rgb += c;
  return true;
}

std::vector<PeerLight> peerLights(const LightList& lights, const glm::dvec3& camera_position) {
  std::vector<PeerLight> out;
  for (const ref::PreparedLight& p : ref::prepareLights(lights, camera_position)) {
    PeerLight l;
    l.type = p.type;
    l.position = glm::vec3(p.position);
    l.ab = glm::vec3(p.ab);
    l.ab2 = float(p.ab2);
    l.axis = glm::vec3(p.axis);
    l.radiance = glm::vec3(p.radiance);
    l.threshold = float(p.threshold);
    l.spot_scale = float(p.spot_scale);
    l.spot_offset = float(p.spot_offset);
    l.diffuse_only = p.diffuse_only;
    l.stencil = p.stencil_mask;
    l.num_planes = p.num_clip_planes;
    for (int i = 0; i < p.num_clip_planes; ++i) l.planes[i] = glm::vec4(p.clip_planes[i]);
    // Bounds widened by a relative margin: float positions carry ~1e-6 relative error.
    const float pad = 1e-4f * (1.0f + float(glm::length(p.bound_center) + p.bound_radius));
    l.box_min = glm::vec3(p.box_min) - pad;
    l.box_max = glm::vec3(p.box_max) + pad;
    l.center = glm::vec3(p.bound_center);
    l.radius = float(p.bound_radius) + pad;
    out.push_back(l);
  }
  return out;
}

struct PeerFrame {
  const GBuffer* g = nullptr;
  ts_FrameConstants fc{};
  std::vector<PeerLight> lights;
  float srgb[256];
  HdrImage* out = nullptr;
  int tiles_x = 0, tiles = 0;
  std::atomic<int> next{0};
};

glm::vec3 position(const ts_FrameConstants& fc, int x, int y, uint32_t depth24) {
  const float xn = (float(x) + 0.5f) * fc.ndc_scale[0] - 1.0f, yn = 1.0f - (float(y) + 0.5f) * fc.ndc_scale[1];
  const float t = (float(depth24) - fc.depth_origin_hi) - fc.depth_origin_lo;
  float r[4];
  for (int i = 0; i < 4; ++i) r[i] = fc.cx[i] * xn + fc.cy[i] * yn + fc.cd[i] * t + fc.c0[i];
  return glm::vec3(r[0], r[1], r[2]) / r[3];
}

PeerSurface decode(const PeerFrame& f, size_t i, const glm::vec3& P) {
  const GBuffer& g = *f.g;
  auto byte = [](uint32_t w, int k) { return uint8_t(w >> (8 * k)); };
  PeerSurface s;
  s.P = P;
  s.V = glm::normalize(-P);
  const glm::vec3 n(byte(g.gb0[i], 0) / 127.5f - 1.0f, byte(g.gb0[i], 1) / 127.5f - 1.0f, byte(g.gb0[i], 2) / 127.5f - 1.0f);
  s.N = glm::dot(n, n) > 0.0f ? glm::normalize(n) : s.V;
  s.power = std::exp2(float(TS_SPEC_POWER_MIN_LOG2) + float(TS_SPEC_POWER_RANGE_LOG2) * (byte(g.gb0[i], 3) / 255.0f));
  s.albedo = glm::vec3(f.srgb[byte(g.gb1[i], 0)], f.srgb[byte(g.gb1[i], 1)], f.srgb[byte(g.gb1[i], 2)]);
  const float f0 = byte(g.gb1[i], 3) / 255.0f;
  s.m = byte(g.gb2[i], 2) / 255.0f;
  s.material = byte(g.gb2[i], 3);
  s.specular = f0 > 0.0f || s.material == TS_MATERIAL_METALLIC;
  s.f0 = s.material == TS_MATERIAL_METALLIC ? s.albedo : glm::vec3(f0);
  s.stencil = uint8_t(g.z[i] & 0xFFu);
  return s;
}

glm::vec3 ambient(const PeerFrame& f, size_t i, const PeerSurface& s) {
  const uint32_t w3 = f.g->gb3[i];
  const glm::vec3 E = glm::vec3(float(w3 & 0xFFu), float((w3 >> 8) & 0xFFu), float((w3 >> 16) & 0xFFu)) *
                      (float(f.g->irradiance_scale) / 255.0f);
  glm::vec3 base = s.albedo * E;
  if (s.material == TS_MATERIAL_EMISSIVE) base += s.albedo * (s.m * float(TS_EMISSIVE_SCALE));
  return base;
}

void shadeTiles(PeerFrame* f, uint64_t* lit_out) {
  uint64_t lit = 0;
  const GBuffer& g = *f->g;
  std::vector<const PeerLight*> list;
  glm::vec3 pos[kTile * kTile];
  for (int t; (t = f->next.fetch_add(1)) < f->tiles;) {
    const int x0 = (t % f->tiles_x) * kTile, y0 = (t / f->tiles_x) * kTile;
    const int x1 = std::min(x0 + kTile, g.width), y1 = std::min(y0 + kTile, g.height);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const uint32_t z = g.z[g.index(x, y)];
        if (z >= kSkyThreshold) continue;
        const glm::vec3 p = position(f->fc, x, y, z >> 8);
        pos[(y - y0) * kTile + (x - x0)] = p;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    list.clear();
    for (const PeerLight& l : f->lights) {
      if (glm::any(glm::greaterThan(l.box_min, hi)) || glm::any(glm::lessThan(l.box_max, lo))) continue;
      const glm::vec3 d = glm::max(glm::max(lo - l.center, l.center - hi), glm::vec3(0.0f));
      if (glm::dot(d, d) <= l.radius * l.radius) list.push_back(&l);
    }
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const size_t i = g.index(x, y);
        uint16_t* o = &f->out->rgba[4 * i];
        if (g.z[i] >= kSkyThreshold) {
          o[0] = o[1] = o[2] = o[3] = 0;
          continue;
        }
        const PeerSurface s = decode(*f, i, pos[(y - y0) * kTile + (x - x0)]);
        glm::vec3 rgb = ambient(*f, i, s);
        for (const PeerLight* l : list) lit += addLight(*l, s, &rgb) ? 1 : 0;
        o[0] = storeHalf(rgb.x);
        o[1] = storeHalf(rgb.y);
        o[2] = storeHalf(rgb.z);
        o[3] = 0x3C00;
      }
  }
  *lit_out = lit;
}

}  // namespace

bool renderPeerTiledDeferred(const GBuffer& gbuffer, const LightList& lights, int workers, HdrImage* out,
                             PeerStats* stats, std::string* err) {
  const auto t0 = std::chrono::steady_clock::now();
  CameraRelative cam;
  if (!makeCameraRelative(gbuffer.camera, &cam, err)) return false;
  PeerFrame f;
  f.g = &gbuffer;
  f.fc = makeFrameConstants(cam, gbuffer.width, gbuffer.height, gbuffer.irradiance_scale);
  f.lights = peerLights(lights, cam.position);
  for (int i = 0; i < 256; ++i) f.srgb[i] = float(ref::srgbToLinear(uint8_t(i)));
  if (out->width != gbuffer.width || out->height != gbuffer.height) out->resize(gbuffer.width, gbuffer.height);
  f.out = out;
  f.tiles_x = (gbuffer.width + kTile - 1) / kTile;
  f.tiles = f.tiles_x * ((gbuffer.height + kTile - 1) / kTile);
  const int n = std::max(1, workerCount(workers));
  std::vector<uint64_t> lit(size_t(n), 0);
  std::vector<std::thread> threads;
  for (int w = 1; w < n; ++w) threads.emplace_back(shadeTiles, &f, &lit[size_t(w)]);
  shadeTiles(&f, &lit[0]);
  for (std::thread& t : threads) t.join();
  stats->lit_light_pixels = 0;
  for (uint64_t v : lit) stats->lit_light_pixels += v;
  stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

}  // namespace tileshade::cli
