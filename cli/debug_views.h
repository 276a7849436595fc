// cli/debug_views.h — the debug views of a recorded frame (docs/visualisation.md): their names,
// per-subtile values, colour maps and key palette, shared by the PNG views, the EXR layers and
// the HTML report.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cli/png_image.h"
#include "tileshade/frame_recording.h"
#include "scene/hdr_image.h"

namespace tileshade::cli {

/// RGB of a colour map at t in [0, 1] (a perceptual dark-to-bright ramp; the stops are
/// heatStops(), which the HTML page uses too).
void heatColour(double t, uint8_t rgb[3]);
/// The ramp's stops as "#rrggbb", evenly spaced from 0 to 1.
std::vector<std::string> heatStops();
/// "#rrggbb".
std::string hexColour(const uint8_t rgb[3]);

/// Keys by subtile count (most used first) and one distinct colour each.
struct KeyPalette {
  std::vector<uint32_t> keys;
  std::vector<uint64_t> subtiles;
  std::vector<std::array<uint8_t, 3>> colours;
  int indexOf(uint32_t key) const;  ///< -1 when absent
};
KeyPalette makeKeyPalette(const api::FrameRecording& rec);

/// The resolution kinds' colours (index = api::RecordedResolution).
void resolutionColour(api::RecordedResolution r, uint8_t rgb[3]);

/// The frame tonemapped for display: x / (1 + x), sRGB (the compare tonemap); sky is black.
Rgba8Image tonemapped(const HdrImage& image);

struct ViewImage {
  std::string name;    ///< file-name stem, e.g. "key", "subtile-lights"
  std::string legend;  ///< one line: what the colours mean (also in the file name for heat maps)
  Rgba8Image image;
};
/// Every view as a picture (the frame blended under each overlay), for render --debug-png.
std::vector<ViewImage> renderViews(const HdrImage& frame, const api::FrameRecording& rec);

/// Per-subtile values of a heat view ("tile-lights", "subtile-lights", "tile-cost",
/// "subtile-cost") and the top of its scale: the 99th percentile of the non-zero values, so one
/// preempted tile or crowded subtile does not flatten the map. Per-pixel counts are
/// api::FrameRecording::pixelLights() (scaled to their maximum in the PNG view).
std::vector<double> subtileValues(const api::FrameRecording& rec, const std::string& view, double* max);

}  // namespace tileshade::cli
