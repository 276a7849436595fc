// tests/test_svg_chart.cpp — cli/svg_chart.h: escaping, bar lengths, histogram binning and bars, line-chart points, timeline slices.
#include <regex>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "cli/svg_chart.h"

using namespace tileshade::svg;

namespace {

/// The values of attribute `name` of every element `tag` with class `cls`, in document order.
std::vector<double> attrs(const std::string& svg, const std::string& tag, const std::string& cls, const std::string& name) {
  std::vector<double> out;
  const std::regex element("<" + tag + "\\b[^>]*>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), element); it != std::sregex_iterator(); ++it) {
    const std::string e = it->str();
    if (e.find("class=\"" + cls + "\"") == std::string::npos) continue;
    std::smatch m;
    if (std::regex_search(e, m, std::regex("\\b" + name + "=\"([-0-9.]+)\""))) out.push_back(std::stod(m[1]));
  }
  return out;
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("svg: text with markup characters is escaped, so a label cannot open an element", "[plot]") {
  CHECK(escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  CHECK(escape(std::string("x\x01y")) == "xy");
  BarChart c;
  c.bars.push_back({"<script>", 1, "", "#ffffff", "</title><script>"});
  const std::string s = barChart(c);
  CHECK(s.find("<script") == std::string::npos);
  CHECK(count(s, "<svg") == 1);
  CHECK(count(s, "</svg>") == 1);
}

TEST_CASE("svg: bar lengths are proportional to the values, or to their log10 on a log scale", "[plot]") {
  BarChart c;
  c.id = "b";
  c.bar_width = 300;
  c.bars = {{"a", 10, "", "#111111", ""}, {"b", 5, "", "#222222", ""}, {"c", 2.5, "", "#333333", ""}};
  const std::vector<double> w = attrs(barChart(c), "rect", "bar", "width");
  REQUIRE(w.size() == 3);
  CHECK(w[0] == Approx(300));
  CHECK(w[1] == Approx(150));
  CHECK(w[2] == Approx(75));
  c.log_scale = true;
  c.bars = {{"a", 1000, "", "#111111", ""}, {"b", 10, "", "#222222", ""}};
  const std::vector<double> lw = attrs(barChart(c), "rect", "bar", "width");
  REQUIRE(lw.size() == 2);
  CHECK(lw[0] == Approx(300));
  CHECK(lw[1] == Approx(100));  // log10 10 / log10 1000 = 1/3
}

TEST_CASE("svg: binValues counts integer values in unit bins, and histogram bar heights follow the counts", "[plot]") {
  Histogram h;
  h.id = "h";
  binValues({0, 1, 1, 3, 3, 3}, 40, true, &h);
  CHECK(h.bin_width == 1);
  REQUIRE(h.counts.size() == 4);
  CHECK(h.counts == std::vector<uint64_t>{1, 2, 0, 3});
  const std::string s = histogram(h);
  const std::vector<double> heights = attrs(s, "rect", "bin", "height");
  REQUIRE(heights.size() == 4);
  CHECK(heights[1] == Approx(2 * heights[0]));
  CHECK(heights[3] == Approx(3 * heights[0]));
  CHECK(heights[2] == Approx(0));
  CHECK(s.find("lights") == std::string::npos);  // no label it was not given
  // Many distinct values: at most the requested bins, every value counted once.
  std::vector<double> many;
  for (int i = 0; i < 1000; ++i) many.push_back(i);
  binValues(many, 40, true, &h);
  CHECK(h.counts.size() <= 41);
  uint64_t total = 0;
  for (uint64_t n : h.counts) total += n;
  CHECK(total == 1000);
  CHECK(h.bin_width == 25);  // ceil(1000 / 40)
}

TEST_CASE("svg: a line chart places each point linearly between its axis ends", "[plot]") {
  LineChart c;
  c.width = 400;
  c.height = 300;
  c.series.push_back({"s", "#ff0000", {0, 5, 10}, {0, 50, 100}, false});
  const std::string s = lineChart(c);
  std::smatch m;
  REQUIRE(std::regex_search(s, m, std::regex("points=\"([^\"]*)\"")));
  double x[3], y[3];
  REQUIRE(std::sscanf(m[1].str().c_str(), "%lf,%lf %lf,%lf %lf,%lf", &x[0], &y[0], &x[1], &y[1], &x[2], &y[2]) == 6);
  CHECK(x[1] - x[0] == Approx(x[2] - x[1]));  // x 0, 5, 10 equally spaced
  CHECK(y[0] - y[1] == Approx(y[1] - y[2]));
  CHECK(y[0] > y[2]);                          // larger values higher up
  CHECK(count(s, "class=\"marker\"") == 3);
}

TEST_CASE("svg: a timeline slice spans its interval of the lane's width, on its own row", "[plot]") {
  Timeline t;
  t.rows = {"w0", "w1"};
  t.span = 1000;
  t.width = 500;
  t.label_width = 70;
  t.row_height = 26;
  t.slices = {{0, 0, 500, "#ff0000", "first"}, {1, 250, 1000, "#00ff00", "second"}};
  const std::string s = timeline(t);
  const std::vector<double> x = attrs(s, "rect", "tile-slice", "x"), w = attrs(s, "rect", "tile-slice", "width"),
                            y = attrs(s, "rect", "tile-slice", "y");
  REQUIRE(x.size() == 2);
  CHECK(x[0] == Approx(70));
  CHECK(w[0] == Approx(250));
  CHECK(x[1] == Approx(70 + 125));
  CHECK(w[1] == Approx(375));
  CHECK(y[1] - y[0] == Approx(26));
  CHECK(count(s, "<title>first</title>") == 1);
}
