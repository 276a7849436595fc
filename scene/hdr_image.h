// scene/hdr_image.h — the shaded HDR frame (SPEC 4): fp16 RGBA, its store rule and EXR I/O.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/atomic_file.h"

namespace tileshade {

/// Largest finite fp16 value; every stored channel is clamped to [0, kHalfMax].
constexpr float kHalfMax = 65504.0f;

struct HdrImageView;

/// The output frame: interleaved RGBA, each channel an IEEE binary16 bit pattern.
struct HdrImage {
  int width = 0;
  int height = 0;
  std::vector<uint16_t> rgba;  ///< 4 * width * height
  void resize(int w, int h) { width = w; height = h; rgba.assign(size_t(w) * size_t(h) * 4, 0); }
  /// A view of these pixels (valid while this image is neither resized nor destroyed).
  HdrImageView view();
};

/// Where the renderer writes a frame in place: `height` rows of `width` RGBA fp16 pixels,
/// `row_stride` pixels apart (row_stride >= width). Every pixel inside is written once per frame.
struct HdrImageView {
  uint16_t* rgba = nullptr;
  int width = 0;
  int height = 0;
  size_t row_stride = 0;
};

inline HdrImageView HdrImage::view() { return HdrImageView{rgba.data(), width, height, size_t(width)}; }

/// A float RGBA image as read back for comparison (NaN and Inf preserved).
struct FloatImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  ///< 4 * width * height; A = 1 when the file has no A channel
};

/// float -> binary16 with round-to-nearest-even, no clamping (NaN stays NaN, overflow gives Inf).
uint16_t floatToHalf(float f);
/// binary16 -> float, exact (subnormals included).
float halfToFloat(uint16_t h);
/// The store rule of SHADING_REFERENCE 4.2: max(x, 0) (NaN -> 0), then min(x, 65504), then RNE.
uint16_t storeHalf(float f);

/// The fp16 frame as float RGBA (exact), for comparison.
FloatImage toFloatImage(const HdrImage& image);

/// A FileWriter (atomic_file.h) of the image as HALF channels R, G, B, A (ZIP); it checks the
/// image's size first. The image must outlive the writer.
FileWriter hdrExrWriter(const HdrImage& image);
/// Writes hdrExrWriter() through an exclusive temporary file renamed on success.
bool writeHdrExr(const std::string& path, const HdrImage& image, std::string* err);
/// Reads R, G, B and optionally A (any pixel type) of a single-part image as float.
bool readFloatExr(const std::string& path, FloatImage* out, std::string* err);

}  // namespace tileshade
