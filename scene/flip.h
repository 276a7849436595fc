// scene/flip.h — FLIP perceptual image difference (LDR-FLIP and HDR-FLIP) of a test image against a reference.
//
// Implemented from the published definitions: P. Andersson, J. Nilsson, T. Akenine-Möller,
// M. Oskarsson, K. Åström, M. D. Fairchild, "FLIP: A Difference Evaluator for Alternating Images",
// Proc. ACM Comput. Graph. Interact. Tech. (HPG) 3(2), 2020; and P. Andersson, J. Nilsson,
// P. Shirley, T. Akenine-Möller, "Visualizing Errors in Rendered High Dynamic Range Images",
// Eurographics Short Papers 2021 (HDR-FLIP). Every constant below is the paper's.
#pragma once
#include <string>
#include <vector>

#include "scene/hdr_image.h"

namespace tileshade {

/// Observer: a 0.7 m wide 3840-pixel monitor seen from 0.7 m (the paper's default), in pixels
/// per degree of visual angle: 0.7 * (3840 / 0.7) * pi / 180 = 67.02.
double flipDefaultPixelsPerDegree();

/// A per-pixel FLIP error map, every value in [0, 1] (0 = no perceived difference).
struct FlipMap {
  int width = 0, height = 0;
  std::vector<float> error;  ///< width * height, row-major
  double mean() const;
  /// Quantile q in [0, 1] of the map (nearest rank).
  double quantile(double q) const;
};

/// Three-channel planar images (R, G, B planes of width * height each) as FLIP consumes them.
struct RgbPlanes {
  int width = 0, height = 0;
  std::vector<float> r, g, b;
};

/// LDR-FLIP of `test` against `reference`; both sRGB-encoded in [0, 1] (values outside are
/// clamped). Returns false with *err when the sizes differ or are empty.
bool ldrFlip(const RgbPlanes& reference_srgb, const RgbPlanes& test_srgb, double pixels_per_degree,
             FlipMap* out, std::string* err);

/// Exposure range HDR-FLIP derives from the reference (ACES tone mapper, t = 0.85):
/// start = log2(x_085 / Y_max), stop = log2(x_085 / Y_median) with Y the luminance
/// 0.2126 R + 0.7152 G + 0.0722 B and x_085 the input the tone mapper maps to 0.85; exposures
/// = max(2, ceil(stop - start)). A reference whose median luminance is 0 uses the smallest
/// positive luminance instead (our guard: the paper's formula would give +Inf).
struct FlipExposures {
  double start = 0, stop = 0;
  int count = 2;
};
FlipExposures hdrFlipExposures(const FloatImage& reference);

/// HDR-FLIP: for each exposure c in [start, stop], tone-map 2^c x (ACES fit, clamp to [0, 1],
/// sRGB-encode) both images, LDR-FLIP, and keep the per-pixel maximum. Non-finite and negative
/// channels are read as 0. Returns false with *err on a size mismatch.
bool hdrFlip(const FloatImage& reference, const FloatImage& test, double pixels_per_degree, FlipMap* out,
             FlipExposures* exposures, std::string* err);

/// LDR-FLIP on the compare tonemap (x / (1 + x), sRGB; image_compare.h) of two HDR images.
bool ldrFlipOfHdr(const FloatImage& reference, const FloatImage& test, double pixels_per_degree, FlipMap* out,
                  std::string* err);

namespace flip {
struct PreparedFlipImage;
}

/// HDR-FLIP against one reference, its exposures and per-exposure work done once (many tests).
class HdrFlipReference {
 public:
  HdrFlipReference(const FloatImage& reference, double pixels_per_degree);
  ~HdrFlipReference();
  bool evaluate(const FloatImage& test, FlipMap* out, std::string* err) const;
  const FlipExposures& exposures() const { return exposures_; }

 private:
  double exposureAt(int k) const;
  double ppd_;
  int width_ = 0, height_ = 0;
  FlipExposures exposures_;
  std::vector<flip::PreparedFlipImage> prepared_;
};

/// LDR-FLIP on the compare tonemap against one reference (its per-image work done once).
class LdrFlipReference {
 public:
  LdrFlipReference(const FloatImage& reference, double pixels_per_degree);
  ~LdrFlipReference();
  bool evaluate(const FloatImage& test, FlipMap* out, std::string* err) const;

 private:
  double ppd_;
  int width_ = 0, height_ = 0;
  std::vector<flip::PreparedFlipImage> prepared_;  // one element (a vector: the type is incomplete here)
};

/// A magma-like presentation presentation (magma's key colours, linearly interpolated) of a map as 8-bit RGB (3 * width * height bytes).
std::vector<unsigned char> flipMapToRgb8(const FlipMap& map);

}  // namespace tileshade
