// cli/public_scene.cpp — the loaded scene as the public renderer's inputs (see public_scene.h).
#include "cli/public_scene.h"

#include "api/light_conversion.h"

namespace tileshade::cli {

api::GBufferView publicView(const GBuffer& g) {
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

std::vector<api::Light> publicLights(const LightList& lights) {
  std::vector<api::Light> out;
  out.reserve(lights.lights.size());
  for (const Light& l : lights.lights) out.push_back(api::publicLight(l));
  return out;
}

}  // namespace tileshade::cli
