// cli/svg_chart.cpp — SVG text for bar charts, histograms, line charts and timelines (text is the viewer's font).
#include "cli/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tileshade::svg {

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) v = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string attr(const char* name, const std::string& value) { return std::string(" ") + name + "=\"" + escape(value) + "\""; }
std::string attr(const char* name, double value) { return std::string(" ") + name + "=\"" + num(value) + "\""; }

std::string open(const std::string& id, double w, double h, const std::string& extra = "") {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\"" + (id.empty() ? "" : attr("id", id)) + attr("width", w) +
         attr("height", h) + " viewBox=\"0 0 " + num(w) + " " + num(h) + "\"" + extra + ">";
}

std::string text(double x, double y, const std::string& s, const std::string& anchor = "", const std::string& extra = "") {
  return "<text" + attr("x", x) + attr("y", y) + (anchor.empty() ? "" : attr("text-anchor", anchor)) + extra + ">" + escape(s) +
         "</text>";
}

std::string rect(double x, double y, double w, double h, const std::string& fill, const std::string& title = "",
                 const std::string& cls = "") {
  std::string r = "<rect" + attr("x", x) + attr("y", y) + attr("width", std::max(0.0, w)) + attr("height", std::max(0.0, h)) +
                  attr("fill", fill) + (cls.empty() ? "" : attr("class", cls));
  if (title.empty()) return r + "/>";
  return r + "><title>" + escape(title) + "</title></rect>";
}

std::string line(double x0, double y0, double x1, double y1, const std::string& stroke, double width = 1) {
  return "<line" + attr("x1", x0) + attr("y1", y0) + attr("x2", x1) + attr("y2", y1) + attr("stroke", stroke) +
         attr("stroke-width", width) + "/>";
}

}  // namespace

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') out += c;
    }
  }
  return out;
}

std::string barChart(const BarChart& c) {
  double top = 0;
  for (const Bar& b : c.bars) top = std::max(top, c.log_scale ? (b.value > 1 ? std::log10(b.value) : 0.0) : b.value);
  if (c.log_scale) top = std::max(top, 1.0);
  const double w = c.label_width + c.bar_width + c.text_width, h = double(c.bars.size()) * c.row_height + 6 + (c.caption.empty() ? 0 : 18);
  std::string s = open(c.id, w, h);
  for (size_t i = 0; i < c.bars.size(); ++i) {
    const Bar& b = c.bars[i];
    const double y = double(i) * c.row_height;
    const double v = c.log_scale ? (b.value > 1 ? std::log10(b.value) : (b.value > 0 ? 0.02 : 0.0)) : b.value;
    const double len = top > 0 && v > 0 ? std::max(2.0, v / top * c.bar_width) : 0.0;
    s += text(c.label_width - 8, y + 16, b.label, "end");
    s += rect(c.label_width, y + 4, len, c.row_height - 6, b.colour, b.title, "bar");
    s += text(c.label_width + len + 6, y + 16, b.text.empty() ? num(b.value) : b.text);
  }
  if (!c.caption.empty()) s += text(c.label_width, h - 4, c.caption, "", " class=\"caption\"");
  return s + "</svg>";
}

void binValues(const std::vector<double>& values, int max_bins, bool integer_values, Histogram* h) {
  double hi = 0;
  for (double v : values)
    if (std::isfinite(v)) hi = std::max(hi, v);
  max_bins = std::max(1, max_bins);
  double width = (hi + (integer_values ? 1.0 : 0.0)) / max_bins;
  if (integer_values) width = std::max(1.0, std::ceil(width));
  if (!(width > 0)) width = 1;
  const size_t bins = size_t(std::max(1.0, std::floor(hi / width) + 1));
  h->x0 = 0;
  h->bin_width = width;
  h->counts.assign(bins, 0);
  for (double v : values)
    if (std::isfinite(v) && v >= 0) ++h->counts[std::min(bins - 1, size_t(v / width))];
}

std::string histogram(const Histogram& h) {
  const double left = 54, right = h.width - 12, top = 24, bottom = h.height - 40;
  uint64_t peak = 1;
  for (uint64_t c : h.counts) peak = std::max(peak, c);
  double y_lo = 0, y_hi = double(peak);
  const std::vector<double> yt = niceTicks(&y_lo, &y_hi, 4);
  const double n = std::max<size_t>(1, h.counts.size());
  double x_lo = h.x0, x_hi = h.x0 + n * h.bin_width;
  const std::vector<double> xt = niceTicks(&x_lo, &x_hi, 6);
  const double span = h.bin_width * n;
  auto px = [&](double x) { return left + (x - h.x0) / span * (right - left); };
  auto py = [&](double y) { return bottom - y / y_hi * (bottom - top); };
  std::string s = open(h.id, h.width, h.height);
  s += text(left, 14, h.title, "", " class=\"title\"");
  for (double t : yt) {
    s += line(left, py(t), right, py(t), "#3a3e45");
    s += text(left - 6, py(t) + 4, formatTickLabel(t, yt.size() > 1 ? yt[1] - yt[0] : 1), "end");
  }
  for (size_t i = 0; i < h.counts.size(); ++i) {
    const double x0 = h.x0 + double(i) * h.bin_width, x1 = x0 + h.bin_width;
    const std::string range = h.bin_width == 1 ? formatTickLabel(x0, 1) : "[" + num(x0) + ", " + num(x1) + ")";
    s += rect(px(x0) + 0.5, py(double(h.counts[i])), std::max(0.5, px(x1) - px(x0) - 1), bottom - py(double(h.counts[i])),
              h.colour, h.x_label + " " + range + ": " + std::to_string(h.counts[i]) + " " + h.y_label, "bin");
  }
  s += line(left, bottom, right, bottom, "#9aa0a8");
  for (double t : xt) {
    if (t < h.x0 - 1e-9 || t > h.x0 + span + 1e-9) continue;
    s += line(px(t), bottom, px(t), bottom + 4, "#9aa0a8");
    s += text(px(t), bottom + 16, formatTickLabel(t, xt.size() > 1 ? xt[1] - xt[0] : 1), "middle");
  }
  s += text((left + right) / 2, h.height - 6, h.x_label, "middle");
  s += text(12, (top + bottom) / 2, h.y_label, "middle", " transform=\"rotate(-90 12 " + num((top + bottom) / 2) + ")\"");
  return s + "</svg>";
}

std::string lineChart(const LineChart& chart) {
  const bool any_right = std::any_of(chart.series.begin(), chart.series.end(), [](const Series& se) { return se.right_axis; });
  const double left = 90, right = chart.width - (any_right ? 90 : 30), top = 56, bottom = chart.height - 110;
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
  auto px = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * (right - left); };
  auto py = [&](double y, bool r) {
    const double lo = r ? r_lo : l_lo, hi = r ? r_hi : l_hi;
    return bottom - (y - lo) / (hi - lo) * (bottom - top);
  };
  std::string s = open(chart.id, chart.width, chart.height, " font-family=\"sans-serif\" font-size=\"14\"");
  s += rect(0, 0, chart.width, chart.height, "#ffffff");
  const double x_step = xt.size() > 1 ? xt[1] - xt[0] : 1, l_step = lt.size() > 1 ? lt[1] - lt[0] : 1;
  for (double t : xt) {
    s += line(px(t), top, px(t), bottom, "#e1e1e1");
    s += text(px(t), bottom + 20, formatTickLabel(t, x_step), "middle");
  }
  for (double t : lt) {
    s += line(left, py(t, false), right, py(t, false), "#e1e1e1");
    s += text(left - 8, py(t, false) + 5, formatTickLabel(t, l_step), "end");
  }
  if (any_right) {
    const double r_step = rt.size() > 1 ? rt[1] - rt[0] : 1;
    for (double t : rt) s += text(right + 8, py(t, true) + 5, formatTickLabel(t, r_step));
  }
  s += "<rect" + attr("x", left) + attr("y", top) + attr("width", right - left) + attr("height", bottom - top) +
       " fill=\"none\" stroke=\"#000000\"/>";
  std::string left_colour = "#000000", right_colour = "#000000";
  for (auto it = chart.series.rbegin(); it != chart.series.rend(); ++it) (it->right_axis ? right_colour : left_colour) = it->colour;
  s += text(chart.width / 2.0, 28, chart.title, "middle", " font-size=\"17\"");
  s += text((left + right) / 2, bottom + 46, chart.x_label, "middle", " fill=\"#5a5a5a\"");
  const double mid = (top + bottom) / 2;
  s += text(22, mid, chart.left_label, "middle", attr("fill", left_colour) + " transform=\"rotate(-90 22 " + num(mid) + ")\"");
  if (any_right)
    s += text(chart.width - 16, mid, chart.right_label, "middle",
              attr("fill", right_colour) + " transform=\"rotate(90 " + num(chart.width - 16) + " " + num(mid) + ")\"");
  for (const Series& se : chart.series) {
    const size_t n = std::min(se.x.size(), se.y.size());
    std::string pts;
    for (size_t i = 0; i < n; ++i) pts += (i ? " " : "") + num(px(se.x[i])) + "," + num(py(se.y[i], se.right_axis));
    s += "<polyline class=\"series\"" + attr("points", pts) + " fill=\"none\"" + attr("stroke", se.colour) + " stroke-width=\"3\"/>";
    for (size_t i = 0; i < n; ++i)
      s += rect(px(se.x[i]) - 4, py(se.y[i], se.right_axis) - 4, 8, 8, se.colour,
                se.label + ": " + num(se.x[i]) + ", " + num(se.y[i]), "marker");
  }
  double lx = left, ly = bottom + 76;
  for (const Series& se : chart.series) {
    const double w = 40 + 8.0 * double(se.label.size()) + 24;
    if (lx + w > right && lx > left) lx = left, ly += 24;
    s += line(lx, ly - 5, lx + 30, ly - 5, se.colour, 3);
    s += text(lx + 38, ly, se.label);
    lx += w;
  }
  return s + "</svg>\n";
}

std::string timeline(const Timeline& t) {
  const double span = t.span > 0 ? t.span : 1;
  const double w = t.label_width + t.width + 70, h = double(t.rows.size()) * t.row_height + 34;
  std::string s = open(t.id, w, h);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    s += text(4, double(r) * t.row_height + 17, t.rows[r]);
    if (r < t.row_notes.size() && !t.row_notes[r].empty()) s += text(t.label_width + t.width + 4, double(r) * t.row_height + 17, t.row_notes[r]);
  }
  for (const Slice& sl : t.slices)
    s += rect(t.label_width + sl.start / span * t.width, sl.row * t.row_height + 3,
              std::max(0.5, (sl.end - sl.start) / span * t.width), t.row_height - 6, sl.colour, sl.title, "tile-slice");
  for (int k = 0; k <= 4; ++k)
    s += text(t.label_width + k / 4.0 * t.width, double(t.rows.size()) * t.row_height + 20,
              num(k / 4.0 * span / t.unit_divisor) + " " + t.unit_label, "middle");
  return s + "</svg>";
}

std::string formatTickLabel(double v, double step) {
  char buf[32];
  int decimals = 0;  // enough to tell neighbouring ticks apart (2.5 -> "2.5", not "2")
  for (double scaled = std::abs(step); decimals < 4 && std::abs(scaled - std::round(scaled)) > 1e-6 * scaled; scaled *= 10)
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
  for (double x = *lo; x <= *hi + step * 1e-6; x += step) ticks.push_back(std::abs(x) < step * 1e-9 ? 0 : x);
  return ticks;
}

}  // namespace tileshade::svg
