// include/tileshade/scene_files.h — reading the project's scene files (G-buffer EXR, lights JSON)
// and writing the frame as the EXR `tileshade render` writes (docs/formats.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tileshade/frame_views.h"
#include "tileshade/light.h"

namespace tileshade::api {

/// A G-buffer read from a file; owns its planes.
struct GBufferImage {
  int width = 0;
  int height = 0;
  std::vector<uint32_t> planes[5];  ///< gb0, gb1, gb2, gb3, z; width * height words each
  CameraMatrices camera;
  double irradiance_scale = 1.0;
  /// A view of the planes (valid while this image is neither changed nor destroyed).
  GBufferView view() const;
};

/// Reads a G-buffer EXR. False with *error ("<path>: <problem>") on any bad input.
bool readGBufferExr(const std::string& path, GBufferImage* out, std::string* error);
/// Reads and validates a lights JSON file. False with *error naming the file, light and field.
bool readLightsJson(const std::string& path, std::vector<Light>* out, std::string* error);
/// Writes `width * height` RGBA fp16 pixels (tightly packed) as a HALF RGBA EXR, byte for byte
/// what `tileshade render --out` writes, through a temporary file renamed on success.
bool writeImageExr(const std::string& path, const uint16_t* rgba, int width, int height, std::string* error);

}  // namespace tileshade::api
