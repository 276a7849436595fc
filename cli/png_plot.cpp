// cli/png_plot.cpp — raster drawing, the 5x7 font, PNG encoding (zlib) and the line chart.
#include "cli/png_plot.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "scene/atomic_file.h"

namespace tileshade::plot {

namespace {

struct Glyph {
  char c;
  uint8_t rows[9];  ///< bit 4 = leftmost column; rows 7-8 are descenders
};

// clang-format off
constexpr Glyph kFont[] = {
  {' ', {0,0,0,0,0,0,0}},
  {'0', {0x0E,0x11,0x13,0x15,0x19,0x11,0x0E}}, {'1', {0x04,0x0C,0x04,0x04,0x04,0x04,0x0E}},
  {'2', {0x0E,0x11,0x01,0x02,0x04,0x08,0x1F}}, {'3', {0x1F,0x02,0x04,0x02,0x01,0x11,0x0E}},
  {'4', {0x02,0x06,0x0A,0x12,0x1F,0x02,0x02}}, {'5', {0x1F,0x10,0x1E,0x01,0x01,0x11,0x0E}},
  {'6', {0x06,0x08,0x10,0x1E,0x11,0x11,0x0E}}, {'7', {0x1F,0x01,0x02,0x04,0x08,0x08,0x08}},
  {'8', {0x0E,0x11,0x11,0x0E,0x11,0x11,0x0E}}, {'9', {0x0E,0x11,0x11,0x0F,0x01,0x02,0x0C}},
  {'A', {0x0E,0x11,0x11,0x11,0x1F,0x11,0x11}}, {'B', {0x1E,0x11,0x11,0x1E,0x11,0x11,0x1E}},
  {'C', {0x0E,0x11,0x10,0x10,0x10,0x11,0x0E}}, {'D', {0x1C,0x12,0x11,0x11,0x11,0x12,0x1C}},
  {'E', {0x1F,0x10,0x10,0x1E,0x10,0x10,0x1F}}, {'F', {0x1F,0x10,0x10,0x1E,0x10,0x10,0x10}},
  {'G', {0x0E,0x11,0x10,0x17,0x11,0x11,0x0F}}, {'H', {0x11,0x11,0x11,0x1F,0x11,0x11,0x11}},
  {'I', {0x0E,0x04,0x04,0x04,0x04,0x04,0x0E}}, {'J', {0x07,0x02,0x02,0x02,0x02,0x12,0x0C}},
  {'K', {0x11,0x12,0x14,0x18,0x14,0x12,0x11}}, {'L', {0x10,0x10,0x10,0x10,0x10,0x10,0x1F}},
  {'M', {0x11,0x1B,0x15,0x15,0x11,0x11,0x11}}, {'N', {0x11,0x11,0x19,0x15,0x13,0x11,0x11}},
  {'O', {0x0E,0x11,0x11,0x11,0x11,0x11,0x0E}}, {'P', {0x1E,0x11,0x11,0x1E,0x10,0x10,0x10}},
  {'Q', {0x0E,0x11,0x11,0x11,0x15,0x12,0x0D}}, {'R', {0x1E,0x11,0x11,0x1E,0x14,0x12,0x11}},
  {'S', {0x0F,0x10,0x10,0x0E,0x01,0x01,0x1E}}, {'T', {0x1F,0x04,0x04,0x04,0x04,0x04,0x04}},
  {'U', {0x11,0x11,0x11,0x11,0x11,0x11,0x0E}}, {'V', {0x11,0x11,0x11,0x11,0x11,0x0A,0x04}},
  {'W', {0x11,0x11,0x11,0x15,0x15,0x15,0x0A}}, {'X', {0x11,0x11,0x0A,0x04,0x0A,0x11,0x11}},
  {'Y', {0x11,0x11,0x11,0x0A,0x04,0x04,0x04}}, {'Z', {0x1F,0x01,0x02,0x04,0x08,0x10,0x1F}},
  {'a', {0x00,0x00,0x0E,0x01,0x0F,0x11,0x0F}}, {'b', {0x10,0x10,0x16,0x19,0x11,0x11,0x1E}},
  {'c', {0x00,0x00,0x0E,0x10,0x10,0x11,0x0E}}, {'d', {0x01,0x01,0x0D,0x13,0x11,0x11,0x0F}},
  {'e', {0x00,0x00,0x0E,0x11,0x1F,0x10,0x0E}}, {'f', {0x06,0x09,0x08,0x1C,0x08,0x08,0x08}},
  {'g', {0x00,0x00,0x0F,0x11,0x11,0x11,0x0F,0x01,0x0E}}, {'h', {0x10,0x10,0x16,0x19,0x11,0x11,0x11}},
  {'i', {0x04,0x00,0x0C,0x04,0x04,0x04,0x0E}}, {'j', {0x02,0x00,0x06,0x02,0x02,0x02,0x02,0x12,0x0C}},
  {'k', {0x10,0x10,0x12,0x14,0x18,0x14,0x12}}, {'l', {0x0C,0x04,0x04,0x04,0x04,0x04,0x0E}},
  {'m', {0x00,0x00,0x1A,0x15,0x15,0x11,0x11}}, {'n', {0x00,0x00,0x16,0x19,0x11,0x11,0x11}},
  {'o', {0x00,0x00,0x0E,0x11,0x11,0x11,0x0E}}, {'p', {0x00,0x00,0x1E,0x11,0x11,0x11,0x1E,0x10,0x10}},
  {'q', {0x00,0x00,0x0F,0x11,0x11,0x11,0x0F,0x01,0x01}}, {'r', {0x00,0x00,0x16,0x19,0x10,0x10,0x10}},
  {'s', {0x00,0x00,0x0E,0x10,0x0E,0x01,0x1E}}, {'t', {0x08,0x08,0x1C,0x08,0x08,0x09,0x06}},
  {'u', {0x00,0x00,0x11,0x11,0x11,0x13,0x0D}}, {'v', {0x00,0x00,0x11,0x11,0x11,0x0A,0x04}},
  {'w', {0x00,0x00,0x11,0x11,0x15,0x15,0x0A}}, {'x', {0x00,0x00,0x11,0x0A,0x04,0x0A,0x11}},
  {'y', {0x00,0x00,0x11,0x11,0x11,0x11,0x0F,0x01,0x0E}}, {'z', {0x00,0x00,0x1F,0x02,0x04,0x08,0x1F}},
  {'.', {0x00,0x00,0x00,0x00,0x00,0x0C,0x0C}}, {',', {0x00,0x00,0x00,0x00,0x00,0x0C,0x0C,0x04,0x08}},
  {'%', {0x18,0x19,0x02,0x04,0x08,0x13,0x03}}, {'(', {0x02,0x04,0x08,0x08,0x08,0x04,0x02}},
  {')', {0x08,0x04,0x02,0x02,0x02,0x04,0x08}}, {'-', {0x00,0x00,0x00,0x1F,0x00,0x00,0x00}},
  {'+', {0x00,0x04,0x04,0x1F,0x04,0x04,0x00}}, {'/', {0x00,0x01,0x02,0x04,0x08,0x10,0x00}},
  {':', {0x00,0x0C,0x0C,0x00,0x0C,0x0C,0x00}}, {'=', {0x00,0x00,0x1F,0x00,0x1F,0x00,0x00}},
  {'_', {0x00,0x00,0x00,0x00,0x00,0x00,0x1F}}, {'<', {0x02,0x04,0x08,0x10,0x08,0x04,0x02}},
  {'>', {0x08,0x04,0x02,0x01,0x02,0x04,0x08}}, {'*', {0x00,0x04,0x15,0x0E,0x15,0x04,0x00}},
  {'?', {0x0E,0x11,0x01,0x02,0x04,0x00,0x04}},
};
// clang-format on

const Glyph& glyphFor(char c) {
  for (const Glyph& g : kFont)
    if (g.c == c) return g;
  return kFont[sizeof(kFont) / sizeof(kFont[0]) - 1];  // '?'
}

constexpr int kAdvance = 6;  // 5 columns + 1 of spacing

void appendU32(std::vector<uint8_t>* v, uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v->push_back(uint8_t(x >> s));
}

void appendChunk(std::vector<uint8_t>* png, const char type[4], const uint8_t* data, size_t size) {
  appendU32(png, uint32_t(size));
  const size_t start = png->size();
  png->insert(png->end(), type, type + 4);
  png->insert(png->end(), data, data + size);
  const uLong crc = crc32(0L, png->data() + start, uInt(png->size() - start));
  appendU32(png, uint32_t(crc));
}


}  // namespace

Raster::Raster(int width, int height, Rgb background)
    : width_(std::max(1, width)), height_(std::max(1, height)), rgb_(size_t(width_) * size_t(height_) * 3) {
  for (size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Rgb Raster::get(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
  const size_t i = (size_t(y) * size_t(width_) + size_t(x)) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Raster::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const size_t i = (size_t(y) * size_t(width_) + size_t(x)) * 3;
  rgb_[i] = c.r;
  rgb_[i + 1] = c.g;
  rgb_[i + 2] = c.b;
}

void Raster::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  for (int y = std::max(0, y0); y <= std::min(height_ - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(width_ - 1, x1); ++x) set(x, y, c);
}

void Raster::rect(int x0, int y0, int x1, int y1, Rgb c) {
  line(x0, y0, x1, y0, c);
  line(x1, y0, x1, y1, c);
  line(x1, y1, x0, y1, c);
  line(x0, y1, x0, y0, c);
}

void Raster::line(int x0, int y0, int x1, int y1, Rgb c, int thickness) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  const int lo = -(thickness - 1) / 2, hi = thickness / 2;
  int e = dx + dy;
  for (;;) {
    fillRect(x0 + lo, y0 + lo, x0 + hi, y0 + hi, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * e;
    if (e2 >= dy) {
      e += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      e += dx;
      y0 += sy;
    }
  }
}

void Raster::text(int x, int y, const std::string& s, Rgb c, int scale) {
  for (size_t k = 0; k < s.size(); ++k) {
    const Glyph& g = glyphFor(s[k]);
    for (int row = 0; row < 9; ++row)
      for (int col = 0; col < 5; ++col)
        if (g.rows[row] >> (4 - col) & 1) {
          const int px = x + (int(k) * kAdvance + col) * scale, py = y + row * scale;
          fillRect(px, py, px + scale - 1, py + scale - 1, c);
        }
  }
}

void Raster::textUp(int x, int y, const std::string& s, Rgb c, int scale) {
  // Glyph pixel (u along the text, v down the glyph) lands at (x + v, y - u).
  for (size_t k = 0; k < s.size(); ++k) {
    const Glyph& g = glyphFor(s[k]);
    for (int row = 0; row < 9; ++row)
      for (int col = 0; col < 5; ++col)
        if (g.rows[row] >> (4 - col) & 1) {
          const int px = x + row * scale, py = y - (int(k) * kAdvance + col + 1) * scale + 1;
          fillRect(px, py, px + scale - 1, py + scale - 1, c);
        }
  }
}

int Raster::textWidth(const std::string& s, int scale) {
  return s.empty() ? 0 : (int(s.size()) * kAdvance - 1) * scale;
}

std::vector<uint8_t> encodePng(const Raster& image) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> png(kSignature, kSignature + 8);
  std::vector<uint8_t> ihdr;
  appendU32(&ihdr, uint32_t(image.width()));
  appendU32(&ihdr, uint32_t(image.height()));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8-bit, RGB, deflate, filter method 0, no interlace
  appendChunk(&png, "IHDR", ihdr.data(), ihdr.size());
  const size_t stride = size_t(image.width()) * 3;
  std::vector<uint8_t> raw;
  raw.reserve((stride + 1) * size_t(image.height()));
  for (int y = 0; y < image.height(); ++y) {
    raw.push_back(0);  // filter type None
    const uint8_t* row = image.rgb().data() + size_t(y) * stride;
    raw.insert(raw.end(), row, row + stride);
  }
  uLongf packed_size = compressBound(uLong(raw.size()));
  std::vector<uint8_t> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), uLong(raw.size()), 9) != Z_OK) return {};
  appendChunk(&png, "IDAT", packed.data(), size_t(packed_size));
  appendChunk(&png, "IEND", nullptr, 0);
  return png;
}

bool writePng(const std::string& path, const Raster& image, std::string* err) {
  const std::vector<uint8_t> png = encodePng(image);
  if (png.empty()) {
    *err = path + ": PNG compression failed";
    return false;
  }
  return writeBytesAtomically(path, std::string(png.begin(), png.end()), err);
}

std::string formatTickLabel(double v, double step) {
  char buf[32];
  int decimals = 0;  // enough to tell neighbouring ticks apart (2.5 -> "2.5", not "2")
  for (double scaled = std::abs(step); decimals < 4 && std::abs(scaled - std::round(scaled)) > 1e-6 * scaled;
       scaled *= 10)
    ++decimals;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::vector<double> niceTicks(double* lo, double* hi, int target) {
  if (!(*hi > *lo)) *hi = *lo + 1;
  const double raw = (*hi - *lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag * 10;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag * 1.0000001) {
      step = m * mag;
      break;
    }
  *lo = std::floor(*lo / step + 1e-9) * step;
  *hi = std::ceil(*hi / step - 1e-9) * step;
  std::vector<double> ticks;
  for (double t = *lo; t <= *hi + step * 1e-6; t += step) ticks.push_back(std::abs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}

Raster renderLineChart(const LineChart& chart) {
  const Rgb white{255, 255, 255}, black{0, 0, 0}, grid{225, 225, 225}, grey{90, 90, 90};
  const int s = 2;  // font scale
  Raster img(chart.width, chart.height, white);
  const bool any_right = std::any_of(chart.series.begin(), chart.series.end(),
                                     [](const Series& se) { return se.right_axis; });
  const int left = 96, right = chart.width - (any_right ? 96 : 30), top = 64, bottom = chart.height - 124;

  // Ranges.
  double x_lo = 1e300, x_hi = -1e300, l_lo = 1e300, l_hi = -1e300, r_lo = 1e300, r_hi = -1e300;
  for (const Series& se : chart.series)
    for (size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
      x_lo = std::min(x_lo, se.x[i]);
      x_hi = std::max(x_hi, se.x[i]);
      double& lo = se.right_axis ? r_lo : l_lo;
      double& hi = se.right_axis ? r_hi : l_hi;
      lo = std::min(lo, se.y[i]);
      hi = std::max(hi, se.y[i]);
    }
  if (x_lo > x_hi) x_lo = 0, x_hi = 1;
  if (l_lo > l_hi) l_lo = 0, l_hi = 1;
  if (r_lo > r_hi) r_lo = 0, r_hi = 1;
  if (chart.left_from_zero) l_lo = std::min(0.0, l_lo);
  if (chart.right_fixed) r_lo = chart.right_min, r_hi = chart.right_max;
  const std::vector<double> xt = niceTicks(&x_lo, &x_hi, 8), lt = niceTicks(&l_lo, &l_hi, 6);
  std::vector<double> rt;
  if (chart.right_fixed) {
    for (int i = 0; i <= 5; ++i) rt.push_back(r_lo + (r_hi - r_lo) * i / 5);
  } else {
    rt = niceTicks(&r_lo, &r_hi, 6);
  }
  auto px = [&](double x) { return left + int(std::lround((x - x_lo) / (x_hi - x_lo) * (right - left))); };
  auto py = [&](double y, bool r) {
    const double lo = r ? r_lo : l_lo, hi = r ? r_hi : l_hi;
    return bottom - int(std::lround((y - lo) / (hi - lo) * (bottom - top)));
  };

  // Grid and ticks.
  const double x_step = xt.size() > 1 ? xt[1] - xt[0] : 1, l_step = lt.size() > 1 ? lt[1] - lt[0] : 1;
  for (double t : xt) {
    const int x = px(t);
    img.line(x, top, x, bottom, grid);
    img.line(x, bottom, x, bottom + 6, black);
    const std::string lab = formatTickLabel(t, x_step);
    img.text(x - Raster::textWidth(lab, s) / 2, bottom + 12, lab, black, s);
  }
  for (double t : lt) {
    const int y = py(t, false);
    img.line(left, y, right, y, grid);
    img.line(left - 6, y, left, y, black);
    const std::string lab = formatTickLabel(t, l_step);
    img.text(left - 10 - Raster::textWidth(lab, s), y - Raster::textHeight(s) / 2, lab, black, s);
  }
  if (any_right) {
    const double r_step = rt.size() > 1 ? rt[1] - rt[0] : 1;
    for (double t : rt) {
      const int y = py(t, true);
      img.line(right, y, right + 6, y, black);
      img.text(right + 10, y - Raster::textHeight(s) / 2, formatTickLabel(t, r_step), black, s);
    }
  }
  img.rect(left, top, right, bottom, black);

  // Labels: title, x label, y labels coloured like their first series.
  Rgb left_colour = black, right_colour = black;
  for (auto it = chart.series.rbegin(); it != chart.series.rend(); ++it)
    (it->right_axis ? right_colour : left_colour) = it->colour;
  img.text((chart.width - Raster::textWidth(chart.title, s)) / 2, 20, chart.title, black, s);
  img.text((left + right - Raster::textWidth(chart.x_label, s)) / 2, bottom + 42, chart.x_label, grey, s);
  img.textUp(14, (top + bottom + Raster::textWidth(chart.left_label, s)) / 2, chart.left_label, left_colour, s);
  if (any_right)
    img.textUp(chart.width - 14 - Raster::textHeight(s),
               (top + bottom + Raster::textWidth(chart.right_label, s)) / 2, chart.right_label, right_colour, s);

  // Series.
  for (const Series& se : chart.series) {
    const size_t n = std::min(se.x.size(), se.y.size());
    for (size_t i = 0; i + 1 < n; ++i)
      img.line(px(se.x[i]), py(se.y[i], se.right_axis), px(se.x[i + 1]), py(se.y[i + 1], se.right_axis),
               se.colour, 3);
    for (size_t i = 0; i < n; ++i) {
      const int x = px(se.x[i]), y = py(se.y[i], se.right_axis);
      img.fillRect(x - 4, y - 4, x + 4, y + 4, se.colour);
    }
  }

  // Legend: one row under the x-axis label, entries side by side (wrapping when needed).
  int lx = left, ly = bottom + 72;
  for (const Series& se : chart.series) {
    const int w = 44 + Raster::textWidth(se.label, s) + 28;
    if (lx + w > right && lx > left) {
      lx = left;
      ly += 24;
    }
    const int y = ly + Raster::textHeight(s) / 2;
    img.line(lx, y, lx + 32, y, se.colour, 3);
    img.fillRect(lx + 12, y - 4, lx + 20, y + 4, se.colour);
    img.text(lx + 42, ly, se.label, black, s);
    lx += w;
  }
  return img;
}

}  // namespace tileshade::plot
