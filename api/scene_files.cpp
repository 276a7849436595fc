// api/scene_files.cpp — the public scene-file helpers over scene/'s readers and EXR writer.
#include "tileshade/scene_files.h"

#include <cstring>

#include "api/light_conversion.h"
#include "scene/gbuffer.h"
#include "scene/hdr_image.h"
#include "scene/lights.h"

namespace tileshade::api {

GBufferView GBufferImage::view() const {
  GBufferView v;
  v.width = width;
  v.height = height;
  for (int p = 0; p < 5; ++p) v.planes[p] = planes[p].data();
  v.row_stride = size_t(width);
  v.camera = camera;
  v.irradiance_scale = irradiance_scale;
  return v;
}

bool readGBufferExr(const std::string& path, GBufferImage* out, std::string* error) {
  GBuffer g;
  if (!tileshade::readGBufferExr(path, &g, error)) return false;
  GBufferImage img;
  img.width = g.width;
  img.height = g.height;
  std::vector<uint32_t>* planes[5] = {&g.gb0, &g.gb1, &g.gb2, &g.gb3, &g.z};
  for (int p = 0; p < 5; ++p) img.planes[p] = std::move(*planes[p]);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      img.camera.world_to_camera[c * 4 + r] = g.camera.world_to_camera[c][r];
      img.camera.world_to_ndc[c * 4 + r] = g.camera.world_to_ndc[c][r];
    }
  img.irradiance_scale = g.irradiance_scale;
  *out = std::move(img);
  return true;
}

bool readLightsJson(const std::string& path, std::vector<Light>* out, std::string* error) {
  LightList list;
  if (!tileshade::readLightsJson(path, &list, error)) return false;
  out->clear();
  out->reserve(list.lights.size());
  for (const tileshade::Light& l : list.lights) out->push_back(publicLight(l));
  return true;
}

bool writeImageExr(const std::string& path, const uint16_t* rgba, int width, int height, std::string* error) {
  if (!rgba || width < 1 || height < 1 || width > kMaxDimension || height > kMaxDimension ||
      int64_t(width) * height > kMaxPixels) {
    *error = path + ": cannot write a " + std::to_string(width) + "x" + std::to_string(height) +
             (rgba ? " image" : " image without pixels");
    return false;
  }
  HdrImage image;
  image.resize(width, height);
  std::memcpy(image.rgba.data(), rgba, image.rgba.size() * sizeof(uint16_t));
  return writeHdrExr(path, image, error);
}

}  // namespace tileshade::api
