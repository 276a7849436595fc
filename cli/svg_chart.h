// cli/svg_chart.h — charts written as SVG text (the report's charts, `bench --plot`): bars, histograms, line charts, timelines.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tileshade::svg {

/// Text safe inside an SVG/XML element or attribute (& < > " ' escaped; control characters dropped).
std::string escape(const std::string& text);

/// Horizontal bars, one labelled row each (the culling funnel, key frequency).
struct Bar {
  std::string label;   ///< left of the bar
  double value = 0;    ///< bar length (linear, or log10 with log_scale)
  std::string text;    ///< right of the bar ("" = the value)
  std::string colour;  ///< "#rrggbb"
  std::string title;   ///< hover text ("" = none)
};
struct BarChart {
  std::string id, caption;  ///< element id (class "chart"); caption under the bars ("" = none)
  std::vector<Bar> bars;
  bool log_scale = false;   ///< bar length ~ log10(value) (values <= 0 draw no bar)
  int label_width = 150, bar_width = 300, row_height = 22;
  int text_width = 110;     ///< room right of the longest bar for its text
};
std::string barChart(const BarChart& chart);

/// Vertical bars over equal-width bins of an x axis, with both axes ticked (light-count and cost histograms).
struct Histogram {
  std::string id, title, x_label, y_label;
  double x0 = 0, bin_width = 1;     ///< bin i covers [x0 + i w, x0 + (i + 1) w)
  std::vector<uint64_t> counts;
  std::string colour = "#e8a33d";
  int width = 420, height = 220;
};
std::string histogram(const Histogram& h);
/// Bins `values` into at most `max_bins` bins of an integer-friendly width starting at 0 (all
/// values >= 0; non-finite ones are skipped). Sets x0 = 0, bin_width and counts.
void binValues(const std::vector<double>& values, int max_bins, bool integer_values, Histogram* h);

/// Lines with square markers against a left and optionally a right y axis (bench's overlay sweep).
struct Series {
  std::string label, colour;
  std::vector<double> x, y;
  bool right_axis = false;
};
struct LineChart {
  std::string id, title, x_label, left_label, right_label;
  std::vector<Series> series;
  bool left_from_zero = true;   ///< the left axis starts at 0 (else at the data minimum)
  bool right_fixed = false;     ///< the right axis spans [right_min, right_max] exactly
  double right_min = 0, right_max = 100;
  int width = 960, height = 600;
};
std::string lineChart(const LineChart& chart);

/// One row per lane, one rectangle per interval (the per-worker tile timeline).
struct Slice {
  int row = 0;
  double start = 0, end = 0;
  std::string colour, title;
};
struct Timeline {
  std::string id;
  std::vector<std::string> rows;        ///< lane labels
  std::vector<std::string> row_notes;   ///< right of each lane ("" = none)
  std::vector<Slice> slices;
  double span = 1;                      ///< the x axis covers [0, span]
  std::string unit_label = "us";        ///< tick labels are value / unit_divisor + " " + unit_label
  double unit_divisor = 1000;
  int label_width = 70, width = 1100, row_height = 26;
};
std::string timeline(const Timeline& t);

/// Tick positions for [lo, hi] at a 1-2-5 step giving about `target` ticks; widens lo/hi to whole steps.
std::vector<double> niceTicks(double* lo, double* hi, int target);
/// A tick value with as many decimals as its step needs (step 2.5: "7.5", step 10: "20").
std::string formatTickLabel(double v, double step);

}  // namespace tileshade::svg
