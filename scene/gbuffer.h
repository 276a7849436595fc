// scene/gbuffer.h — one frame's G-buffer in memory (SPEC 3.1) and its OpenEXR reader/writer.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/atomic_file.h"

namespace tileshade {

/// A pixel is sky when its Z24S8 word is at or above this value (depth24 == 0xFFFFFF).
constexpr uint32_t kSkyThreshold = 0xFFFFFF00u;
/// Largest pixel count any reader accepts (8192 x 8192). Checked from the header before any
/// pixel memory is allocated, so a damaged file cannot make us allocate without bound.
constexpr int64_t kMaxPixels = int64_t(8192) * 8192;
/// Largest width or height accepted.
constexpr int kMaxDimension = 65536;

/// The camera of a frame. Matrices use GLM's column-vector convention (p' = M * p); their
/// element layout equals Imath's row-vector M44f, so m[i][j] copies straight across.
struct Camera {
  glm::dmat4 world_to_camera{1.0};
  glm::dmat4 world_to_ndc{1.0};
};

struct GBufferView;

/// The five UINT channels of SPEC 3.1, row-major, row 0 at the top of the data window.
struct GBuffer {
  int width = 0;
  int height = 0;
  std::vector<uint32_t> gb0, gb1, gb2, gb3, z;
  Camera camera;
  double irradiance_scale = 1.0;

  size_t pixelCount() const { return size_t(width) * size_t(height); }
  size_t index(int x, int y) const { return size_t(y) * size_t(width) + size_t(x); }
  /// Allocates all channels for width x height, zero-filled.
  void resize(int w, int h);
  /// Pixel i sees the sky: no surface (GB0, GB1, GB3 zero), full sky visibility with envmap 0 and
  /// the standard material (GB2 = 255), depth kSkyThreshold with stencil 0.
  void setSkyPixel(size_t i) {
    gb0[i] = 0;
    gb1[i] = 0;
    gb2[i] = 255u;
    gb3[i] = 0;
    z[i] = kSkyThreshold;
  }
  /// A view of these planes (valid while this G-buffer is neither resized nor destroyed).
  GBufferView view() const;
};

/// A G-buffer the renderer reads in place: five planes of `height` rows, `row_stride` words apart
/// (row_stride >= width), in the order gb0, gb1, gb2, gb3, z (TS_GB0..TS_GBZ of kernel_abi.h).
/// The renderer reads it only during render(); the planes are never written.
struct GBufferView {
  int width = 0;
  int height = 0;
  const uint32_t* planes[5] = {};
  size_t row_stride = 0;
  Camera camera;
  double irradiance_scale = 1.0;
};

inline GBufferView GBuffer::view() const {
  return GBufferView{width, height, {gb0.data(), gb1.data(), gb2.data(), gb3.data(), z.data()}, size_t(width),
                     camera, irradiance_scale};
}

/// Reads a single-part scanline or tiled G-buffer EXR. On failure returns false and sets *err to
/// "<path>: <what is wrong>"; *out is then unspecified.
bool readGBufferExr(const std::string& path, GBuffer* out, std::string* err);

/// Empty when the writer can write a G-buffer of this size, else why not (checked by commands while
/// parsing their options, before a scene is generated).
std::string gbufferSizeProblem(int64_t width, int64_t height);

/// A FileWriter (atomic_file.h) of the G-buffer EXR (ZIP-compressed scanlines); it checks the size
/// and channels first. The G-buffer must outlive the writer.
FileWriter gbufferExrWriter(const GBuffer& gbuffer);

/// Writes gbufferExrWriter() through an exclusive temporary file renamed on success.
bool writeGBufferExr(const std::string& path, const GBuffer& gbuffer, std::string* err);

}  // namespace tileshade
