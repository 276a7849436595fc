// cli/png_plot.h — a small RGB raster with a 5x7 bitmap font, a PNG encoder and a line chart.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tileshade::plot {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(Rgb p, Rgb q) { return p.r == q.r && p.g == q.g && p.b == q.b; }
};

/// An 8-bit RGB image, row-major, row 0 at the top. Drawing outside it is clipped.
class Raster {
 public:
  Raster(int width, int height, Rgb background);
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<uint8_t>& rgb() const { return rgb_; }
  Rgb get(int x, int y) const;
  void set(int x, int y, Rgb c);
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);  ///< inclusive corners
  void rect(int x0, int y0, int x1, int y1, Rgb c);      ///< outline
  /// A line `thickness` pixels wide (square pen).
  void line(int x0, int y0, int x1, int y1, Rgb c, int thickness = 1);
  /// Text in the built-in 5x7 font (ASCII letters, digits, space and .,%()-+/:=_<>?*; descenders
  /// 2 rows below), each font pixel `scale` x `scale`, top-left at (x, y). Others draw as '?'.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1);
  /// The same text rotated 90 degrees counter-clockwise (reads bottom to top); (x, y) is the
  /// bottom-left corner of the first glyph.
  void textUp(int x, int y, const std::string& s, Rgb c, int scale = 1);
  static int textWidth(const std::string& s, int scale = 1);
  static int textHeight(int scale = 1) { return 7 * scale; }

 private:
  int width_, height_;
  std::vector<uint8_t> rgb_;
};

/// The PNG file of a raster: 8-bit RGB, no interlace, filter 0 on every row, zlib-compressed.
std::vector<uint8_t> encodePng(const Raster& image);
/// Writes encodePng() to `path` atomically (whole file or none).
bool writePng(const std::string& path, const Raster& image, std::string* err);

struct Series {
  std::string label;
  Rgb colour;
  std::vector<double> x, y;
  bool right_axis = false;  ///< plotted against the right-hand y axis
};

struct LineChart {
  std::string title, x_label, left_label, right_label;
  std::vector<Series> series;
  bool left_from_zero = true;   ///< the left axis starts at 0 (else at the data minimum)
  bool right_fixed = false;     ///< the right axis spans [right_min, right_max] exactly
  double right_min = 0, right_max = 100;
  int width = 960, height = 600;
};

/// Draws the chart: grid, x axis and one or two y axes with tick labels, each series as a
/// line with square markers, axis labels in the colour of their series, a legend under the x label.
Raster renderLineChart(const LineChart& chart);

/// Tick positions for [lo, hi] at a 1-2-5 step giving about `target` ticks; widens lo/hi to
/// whole steps.
std::vector<double> niceTicks(double* lo, double* hi, int target);
/// A tick value with as many decimals as its step needs (step 2.5: "7.5", step 10: "20").
std::string formatTickLabel(double v, double step);

}  // namespace tileshade::plot
