// tests/support/public_views.h — a scene written field by field into the public API's types
// (independently of api/'s and cli/'s converters), for the API tests.
#pragma once
#include <algorithm>
#include <vector>

#include "scene/default_scene.h"
#include "tileshade/frame_views.h"
#include "tileshade/light.h"

namespace tileshade::test {

namespace api = tileshade::api;

// The scene written field by field into the public types (independently of api/'s converters).
inline api::GBufferView publicView(const tileshade::GBuffer& g) {
  api::GBufferView v;
  v.width = g.width;
  v.height = g.height;
  const std::vector<uint32_t>* planes[5] = {&g.gb0, &g.gb1, &g.gb2, &g.gb3, &g.z};
  for (int p = 0; p < 5; ++p) v.planes[p] = planes[p]->data();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      v.camera.world_to_camera[c * 4 + r] = g.camera.world_to_camera[c][r];
      v.camera.world_to_ndc[c * 4 + r] = g.camera.world_to_ndc[c][r];
    }
  v.irradiance_scale = g.irradiance_scale;
  return v;
}

/// A packed view's planes copied into rows of `stride` words, the spare words set to `fill`: the
/// same G-buffer with a row stride (view.planes point into planes).
struct StridedGBuffer {
  std::vector<uint32_t> planes[5];
  api::GBufferView view;
};
inline StridedGBuffer withRowStride(const api::GBufferView& packed, size_t stride, uint32_t fill) {
  StridedGBuffer s;
  s.view = packed;
  const size_t w = size_t(packed.width), h = size_t(packed.height);
  for (int p = 0; p < 5; ++p) {
    s.planes[p].assign(stride * h, fill);
    for (size_t y = 0; y < h; ++y)
      std::copy_n(packed.planes[p] + y * w, w, s.planes[p].data() + y * stride);
    s.view.planes[p] = s.planes[p].data();
  }
  s.view.row_stride = stride;
  return s;
}

inline std::vector<api::Light> publicLights(const tileshade::LightList& list) {
  std::vector<api::Light> out;
  for (const tileshade::Light& l : list.lights) {
    api::Light p;
    p.type = api::LightType(uint8_t(l.type));
    for (int k = 0; k < 3; ++k) {
      p.position[k] = l.position[k];
      p.end[k] = l.end[k];
      p.direction[k] = l.direction[k];
      p.color[k] = l.color[k];
    }
    p.inner_angle_deg = l.inner_angle_deg;
    p.outer_angle_deg = l.outer_angle_deg;
    p.intensity = l.intensity;
    p.radius = l.radius;
    p.diffuse_only = l.diffuse_only;
    p.num_clip_planes = l.num_clip_planes;
    for (int i = 0; i < l.num_clip_planes; ++i)
      for (int k = 0; k < 4; ++k) p.clip_planes[i][k] = l.clip_planes[i][k];
    p.stencil_mask = l.stencil_mask;
    out.push_back(p);
  }
  return out;
}

}  // namespace tileshade::test
