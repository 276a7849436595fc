// include/tileshade/frame_views.h — the frame data the public renderer reads and writes in place.
//
// No ownership: a view points at memory the caller owns, which must stay valid and unchanged for
// the duration of the Renderer::render() call that reads or writes it (not after).
#pragma once
#include <cstddef>
#include <cstdint>

namespace tileshade::api {

/// A frame's camera. Each matrix is 16 doubles in column-major order (element [c * 4 + r] is row r
/// of column c, as glm::dmat4 and OpenGL store them), for column vectors: p' = M * p.
struct CameraMatrices {
  double world_to_camera[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double world_to_ndc[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

/// The G-buffer of one frame (docs/formats.md, "G-buffer"): five planes of 32-bit words, each
/// `height` rows of `width` words, consecutive rows `row_stride` words apart (0 means `width`).
/// planes[0..3] are GB0..GB3 (packed normal, albedo, material, ...), planes[4] is Z24S8 (depth in
/// the top 24 bits, stencil in the low 8; 0xFFFFFF00 and above is sky). Row 0 is the top row.
struct GBufferView {
  int width = 0;
  int height = 0;
  const uint32_t* planes[5] = {};
  size_t row_stride = 0;
  CameraMatrices camera;
  double irradiance_scale = 1.0;  ///< multiplies every light's contribution (exposure)
};

/// Where a frame is written: `height` rows of `width` pixels, each four IEEE binary16 bit
/// patterns R, G, B, A (sky pixels 0 with A = 0), consecutive rows `row_stride` pixels apart
/// (0 means `width`). Every pixel inside the view is written; nothing outside it is touched.
struct OutputView {
  uint16_t* rgba = nullptr;
  int width = 0;
  int height = 0;
  size_t row_stride = 0;
};

}  // namespace tileshade::api
