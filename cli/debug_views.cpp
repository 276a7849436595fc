// cli/debug_views.cpp — colour maps, the key palette and the PNG views of a recorded frame.
#include "cli/debug_views.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "master_shader/kernel_abi.h"
#include "scene/image_compare.h"

namespace tileshade::cli {

namespace {
// Dark blue -> purple -> red -> orange -> pale yellow (close to matplotlib's "inferno").
constexpr uint8_t kStops[][3] = {{0, 0, 4}, {40, 11, 84}, {101, 21, 110}, {159, 42, 99},
                                 {212, 72, 66}, {245, 125, 21}, {250, 193, 39}, {252, 255, 164}};
constexpr int kStopCount = int(sizeof(kStops) / sizeof(kStops[0]));

void subtileRect(const api::FrameRecording& rec, int t, int s, int* x0, int* y0, int* x1, int* y1) {
  const int tx = t % rec.tilesX(), ty = t / rec.tilesX();
  *x0 = tx * int(TS_TILE_SIZE) + (s & 1) * int(TS_SUBTILE_W);
  *y0 = ty * int(TS_TILE_SIZE) + (s >> 1) * int(TS_SUBTILE_H);
  *x1 = std::min(rec.width(), *x0 + int(TS_SUBTILE_W));
  *y1 = std::min(rec.height(), *y0 + int(TS_SUBTILE_H));
}

void blend(uint8_t* px, const uint8_t rgb[3], double a) {
  for (int c = 0; c < 3; ++c) px[c] = uint8_t(std::lround(px[c] * (1.0 - a) + rgb[c] * a));
}

std::string rangeName(double max) {
  char b[64];
  std::snprintf(b, sizeof b, "0-to-%.0f", max);
  return b;
}
}  // namespace

void heatColour(double t, uint8_t rgb[3]) {
  if (!(t > 0)) t = 0;
  if (t > 1) t = 1;
  const double f = t * (kStopCount - 1);
  const int i = std::min(kStopCount - 2, int(f));
  const double u = f - i;
  for (int c = 0; c < 3; ++c) rgb[c] = uint8_t(std::lround(kStops[i][c] * (1 - u) + kStops[i + 1][c] * u));
}

std::vector<std::string> heatStops() {
  std::vector<std::string> s;
  for (const auto& st : kStops) s.push_back(hexColour(st));
  return s;
}

std::string hexColour(const uint8_t rgb[3]) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return b;
}

int KeyPalette::indexOf(uint32_t key) const {
  for (size_t i = 0; i < keys.size(); ++i)
    if (keys[i] == key) return int(i);
  return -1;
}

KeyPalette makeKeyPalette(const api::FrameRecording& rec) {
  std::map<uint32_t, uint64_t> counts;
  for (const api::SubtileRecord& s : rec.subtiles())
    if (s.passes) ++counts[s.key];
  std::vector<std::pair<uint32_t, uint64_t>> order(counts.begin(), counts.end());
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.second != b.second ? a.second > b.second : a.first < b.first; });
  KeyPalette p;
  for (size_t i = 0; i < order.size(); ++i) {
    p.keys.push_back(order[i].first);
    p.subtiles.push_back(order[i].second);
    // Golden-ratio hue steps, with three lightness/saturation bands so neighbours differ.
    const double h = std::fmod(double(i) * 0.618033988749895, 1.0) * 6.0;
    const double sat = i % 3 == 0 ? 0.85 : i % 3 == 1 ? 0.55 : 0.95, val = i % 3 == 2 ? 0.75 : 0.95;
    const int sector = int(h);
    const double f = h - sector, pv = val * (1 - sat), q = val * (1 - sat * f), tv = val * (1 - sat * (1 - f));
    double r = 0, g = 0, b = 0;
    switch (sector % 6) {
      case 0: r = val, g = tv, b = pv; break;
      case 1: r = q, g = val, b = pv; break;
      case 2: r = pv, g = val, b = tv; break;
      case 3: r = pv, g = q, b = val; break;
      case 4: r = tv, g = pv, b = val; break;
      default: r = val, g = pv, b = q; break;
    }
    p.colours.push_back({uint8_t(std::lround(r * 255)), uint8_t(std::lround(g * 255)), uint8_t(std::lround(b * 255))});
  }
  return p;
}

void resolutionColour(api::RecordedResolution r, uint8_t rgb[3]) {
  static const uint8_t kColours[5][3] = {{0, 0, 0}, {40, 200, 80}, {240, 200, 40}, {60, 170, 255}, {230, 40, 40}};
  const uint8_t* c = kColours[std::min<size_t>(size_t(r), 4)];
  rgb[0] = c[0], rgb[1] = c[1], rgb[2] = c[2];
}

Rgba8Image tonemapped(const HdrImage& image) {
  Rgba8Image out;
  out.resize(image.width, image.height);
  for (size_t i = 0; i < size_t(image.width) * size_t(image.height); ++i) {
    for (int c = 0; c < 3; ++c)
      out.rgba[i * 4 + size_t(c)] = uint8_t(std::lround(tonemapForPsnr(halfToFloat(image.rgba[i * 4 + size_t(c)])) * 255.0));
    out.rgba[i * 4 + 3] = 255;
  }
  return out;
}

std::vector<double> subtileValues(const api::FrameRecording& rec, const std::string& view, double* max) {
  std::vector<double> v(rec.subtiles().size(), 0.0);
  *max = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const api::SubtileRecord& s = rec.subtiles()[i];
    const api::TileRecord& t = rec.tiles()[i / 8];
    if (view == "tile-lights") v[i] = t.lights;
    else if (view == "subtile-lights") v[i] = s.lights[api::kStageNormalCone];
    else if (view == "subtile-cost") v[i] = double(s.cull_ns) + double(s.shade_ns);
    else if (view == "tile-cost") v[i] = double(t.costNs());
    *max = std::max(*max, v[i]);
  }
  {  // scale to the 99th percentile of the non-zero values
    std::vector<double> sorted;
    for (double x : v)
      if (x > 0) sorted.push_back(x);
    std::sort(sorted.begin(), sorted.end());
    *max = sorted.empty() ? 0.0 : sorted[size_t(0.99 * double(sorted.size() - 1))];
  }
  return v;
}

namespace {

/// The views' common drawing: the darkened frame with a legend strip below, subtile fills, the
/// heat-scale strip.
class ViewPainter {
 public:
  static constexpr int kStrip = 12;  // legend strip under each view
  ViewPainter(const HdrImage& frame, const api::FrameRecording& rec) : base_(tonemapped(frame)), rec_(rec) {}

  Rgba8Image canvas() const {
    Rgba8Image im;
    im.resize(base_.width, base_.height + kStrip);
    for (int y = 0; y < base_.height; ++y)
      for (int x = 0; x < base_.width; ++x) {
        const uint8_t* s = base_.at(x, y);
        uint8_t* d = im.at(x, y);
        for (int c = 0; c < 3; ++c) d[c] = uint8_t(s[c] / 2);
        d[3] = 255;
      }
    for (int y = base_.height; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) im.at(x, y)[3] = 255;
    return im;
  }
  /// Subtile i (tile-major, 8 per tile) blended with rgb at opacity a.
  void fillSubtile(Rgba8Image& im, int i, const uint8_t rgb[3], double a) const {
    int x0, y0, x1, y1;
    subtileRect(rec_, i / 8, i % 8, &x0, &y0, &x1, &y1);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) blend(im.at(x, y), rgb, a);
  }
  void heatStrip(Rgba8Image& im) const {
    for (int x = 0; x < im.width; ++x) {
      uint8_t rgb[3];
      heatColour(im.width > 1 ? double(x) / double(im.width - 1) : 0.0, rgb);
      for (int y = base_.height + 2; y < im.height; ++y) std::copy(rgb, rgb + 3, im.at(x, y));
    }
  }
  int frameHeight() const { return base_.height; }

 private:
  Rgba8Image base_;
  const api::FrameRecording& rec_;
};

ViewImage keyView(const ViewPainter& p, const api::FrameRecording& rec) {
  const KeyPalette palette = makeKeyPalette(rec);
  ViewImage v{"key", "a distinct colour per permutation key; strip: keys by use, most used first", p.canvas()};
  for (size_t i = 0; i < rec.subtiles().size(); ++i) {
    const api::SubtileRecord& s = rec.subtiles()[i];
    if (s.passes) p.fillSubtile(v.image, int(i), palette.colours[size_t(palette.indexOf(s.key))].data(), 0.75);
  }
  const int k = std::max<int>(1, int(palette.keys.size()));
  for (int x = 0; x < v.image.width; ++x)
    for (int y = p.frameHeight() + 2; y < v.image.height; ++y)
      if (!palette.keys.empty()) std::copy_n(palette.colours[size_t(std::min(k - 1, x * k / v.image.width))].data(), 3, v.image.at(x, y));
  return v;
}

ViewImage resolutionView(const ViewPainter& p, const api::FrameRecording& rec) {
  ViewImage v{"resolution_green-exact_yellow-superset_blue-resident_red-uber", "resolution kind", p.canvas()};
  for (size_t i = 0; i < rec.subtiles().size(); ++i) {
    const api::SubtileRecord& s = rec.subtiles()[i];
    uint8_t rgb[3];
    resolutionColour(s.resolution, rgb);
    if (s.passes) p.fillSubtile(v.image, int(i), rgb, 0.7);
  }
  return v;
}

ViewImage heatView(const ViewPainter& p, const api::FrameRecording& rec, const char* heat) {
  double max = 0;
  const std::vector<double> val = subtileValues(rec, heat, &max);
  const bool cost = std::string(heat).find("cost") != std::string::npos;
  ViewImage v{std::string(heat) + "_" + rangeName(max) + (cost ? "-ns" : "") + "-p99", "heat map, strip: 0 to p99", p.canvas()};
  for (size_t i = 0; i < rec.subtiles().size(); ++i) {
    if (!rec.subtiles()[i].inside) continue;
    uint8_t rgb[3];
    heatColour(max > 0 ? val[i] / max : 0.0, rgb);
    p.fillSubtile(v.image, int(i), rgb, 0.8);
  }
  p.heatStrip(v.image);
  return v;
}

ViewImage pixelLightsView(const ViewPainter& p, const api::FrameRecording& rec) {
  const uint16_t max = *std::max_element(rec.pixelLights().begin(), rec.pixelLights().end());
  ViewImage v{"pixel-lights_" + rangeName(max), "lights with a non-zero contribution per pixel", p.canvas()};
  for (int y = 0; y < rec.height(); ++y)
    for (int x = 0; x < rec.width(); ++x) {
      uint8_t rgb[3];
      const uint16_t c = rec.pixelLights()[size_t(y) * size_t(rec.width()) + size_t(x)];
      heatColour(max ? double(c) / max : 0.0, rgb);
      blend(v.image.at(x, y), rgb, 0.85);
    }
  p.heatStrip(v.image);
  return v;
}

ViewImage overlayMissView(const ViewPainter& p, const api::FrameRecording& rec) {
  ViewImage v{"overlay-misses_red-miss_magenta-too-large", "overlay cache misses", p.canvas()};
  const uint8_t red[3] = {255, 30, 30}, magenta[3] = {230, 0, 230};
  for (size_t i = 0; i < rec.subtiles().size(); ++i) {
    const api::SubtileRecord& s = rec.subtiles()[i];
    if (s.cache == api::CacheEvent::Miss) p.fillSubtile(v.image, int(i), red, 0.75);
    if (s.cache == api::CacheEvent::TooLarge) p.fillSubtile(v.image, int(i), magenta, 0.75);
  }
  return v;
}

ViewImage cullingErrorView(const ViewPainter& p, const api::FrameRecording& rec) {
  ViewImage v{"culling-errors_green-error", "subtiles where a culled light contributes (pure green)", p.canvas()};
  const uint8_t green[3] = {0, 255, 0};
  for (size_t i = 0; i < rec.subtiles().size(); ++i)
    if (rec.subtiles()[i].culling_errors) p.fillSubtile(v.image, int(i), green, 1.0);
  return v;
}

}  // namespace

std::vector<ViewImage> renderViews(const HdrImage& frame, const api::FrameRecording& rec) {
  const ViewPainter painter(frame, rec);
  std::vector<ViewImage> views;
  views.push_back(keyView(painter, rec));
  views.push_back(resolutionView(painter, rec));
  for (const char* heat : {"tile-lights", "subtile-lights", "tile-cost", "subtile-cost"})
    views.push_back(heatView(painter, rec, heat));
  if (!rec.pixelLights().empty()) views.push_back(pixelLightsView(painter, rec));
  views.push_back(overlayMissView(painter, rec));
  if (rec.options().validate_culling) views.push_back(cullingErrorView(painter, rec));
  return views;
}

}  // namespace tileshade::cli
