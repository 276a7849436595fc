// cli/report_charts.cpp — the report's SVG charts from its data: culling funnel, key frequency, light-count and cost histograms, worker timeline.
#include "cli/report_charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli/debug_views.h"
#include "cli/svg_chart.h"

namespace tileshade::cli {

namespace {

std::string grouped(uint64_t v) {
  std::string s = std::to_string(v);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(size_t(i), ",");
  return s;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * share);
  return buf;
}

std::string heatHex(double t) {
  uint8_t c[3];
  heatColour(std::clamp(t, 0.0, 1.0), c);
  return hexColour(c);
}

std::string funnelChart(const nlohmann::json& d) {
  const nlohmann::json& total = d["funnel"].back();
  const std::pair<const char*, const char*> steps[] = {
      {"lights in file", "lights_in_file"}, {"visible", "visible"},         {"tile refs", "tile_refs"},
      {"after bounds", "after_bounds"},     {"after clip planes", "after_clip_planes"},
      {"after stencil", "after_stencil"},   {"subtile refs", "subtile_refs"}, {"lit pairs (light-pixels)", "lit_pairs"}};
  svg::BarChart c;
  c.id = "chart-funnel";
  c.log_scale = true;
  c.caption = "bar length: log scale";
  const size_t n = std::size(steps);
  for (size_t i = 0; i < n; ++i) {
    const uint64_t v = total[steps[i].second].get<uint64_t>();
    c.bars.push_back({steps[i].first, double(v), grouped(v), heatHex(0.25 + 0.6 * double(i) / double(n)), ""});
  }
  return svg::barChart(c);
}

std::string keyChart(const nlohmann::json& d) {
  constexpr size_t kShown = 24;
  svg::BarChart c;
  c.id = "chart-keys";
  c.label_width = 70;
  c.text_width = 280;
  const nlohmann::json& keys = d["keys"];
  double rest_share = 0, rest_shade = 0;
  size_t rest = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    const nlohmann::json& k = keys[i];
    const double share = k["share"].get<double>(), shade = k["shade_share"].get<double>();
    if (i >= kShown) {
      rest_share += share;
      rest_shade += shade;
      ++rest;
      continue;
    }
    c.bars.push_back({k["id"].get<std::string>(), share,
                      percent(share) + " of subtiles, " + percent(shade) + " of shading", k["colour"].get<std::string>(),
                      k["id"].get<std::string>() + ": " + k["features"].get<std::string>()});
  }
  if (rest) c.bars.push_back({std::to_string(rest) + " more", rest_share, percent(rest_share) + " of subtiles, " + percent(rest_shade) + " of shading", "#6b7078", ""});
  c.caption = "share of the frame's shaded subtiles per key, most used first";
  return svg::barChart(c);
}

std::string lightHistogram(const std::string& id, const std::string& title, const std::string& what,
                           const std::vector<double>& values) {
  svg::Histogram h;
  h.id = id;
  h.title = title;
  h.x_label = "lights";
  h.y_label = what;
  svg::binValues(values, 40, true, &h);
  return svg::histogram(h);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> reportCharts(const nlohmann::json& d, std::span<const uint16_t> pixel_lights) {
  std::vector<std::pair<std::string, std::string>> charts;
  charts.emplace_back("funnel", funnelChart(d));
  charts.emplace_back("keys", keyChart(d));

  const nlohmann::json& tiles = d["tiles"];
  const nlohmann::json& sub = d["subtiles"];
  std::vector<double> tile_lights, tile_cost_us, subtile_lights;
  double span = 1;
  for (const nlohmann::json& t : tiles) {
    span = std::max(span, t["end"].get<double>());
    if (t["worker"].get<int>() < 0) continue;
    tile_lights.push_back(t["lights"].get<double>());
    tile_cost_us.push_back(t["cost"].get<double>() / 1000.0);
  }
  const nlohmann::json& shaded = sub["lights"].back();
  for (size_t i = 0; i < shaded.size(); ++i)
    if (sub["passes"][i].get<int>() > 0) subtile_lights.push_back(shaded[i].get<double>());
  std::string hist = lightHistogram("chart-tile-lights", "lights per tile (after the tile cull)", "tiles", tile_lights) +
                     lightHistogram("chart-subtile-lights", "lights per shaded subtile (after every stage)", "subtiles", subtile_lights);
  if (!pixel_lights.empty()) {
    std::vector<double> px;
    px.reserve(pixel_lights.size());
    for (uint16_t v : pixel_lights)
      if (v) px.push_back(v);
    hist += lightHistogram("chart-pixel-lights", "lights with a non-zero contribution per lit pixel", "pixels", px);
  }
  charts.emplace_back("histograms", hist);
  {
    svg::Histogram h;
    h.id = "chart-tile-cost";
    h.title = "cost per tile (end - start, less the recorder's per-pixel passes)";
    h.x_label = "us";
    h.y_label = "tiles";
    h.colour = "#5b9bd5";
    svg::binValues(tile_cost_us, 40, false, &h);
    charts.emplace_back("cost", svg::histogram(h));
  }

  // Timeline: one lane per worker, one slice per tile coloured by its cost.
  const int workers = d["meta"]["workers"].get<int>();
  const int tiles_x = d["meta"]["tiles_x"].get<int>();
  double max_cost = 0;
  for (double c : tile_cost_us) max_cost = std::max(max_cost, c);
  svg::Timeline tl;
  tl.id = "timeline-svg";
  tl.span = span;
  std::vector<double> busy(size_t(std::max(0, workers)), 0.0);
  for (int w = 0; w < workers; ++w) tl.rows.push_back("worker " + std::to_string(w));
  for (size_t i = 0; i < tiles.size(); ++i) {
    const nlohmann::json& t = tiles[i];
    const int w = t["worker"].get<int>();
    if (w < 0 || w >= workers) continue;
    const double start = t["start"].get<double>(), end = t["end"].get<double>();
    busy[size_t(w)] += end - start;
    const double cost_us = t["cost"].get<double>() / 1000.0;  // the span less the recorder's passes
    char title[160];
    std::snprintf(title, sizeof title, "tile %zu (%zu, %zu): %.1f us .. %.1f us (cost %.1f us), %llu lights", i,
                  i % size_t(tiles_x), i / size_t(tiles_x), start / 1000.0, end / 1000.0, cost_us,
                  (unsigned long long)t["lights"].get<uint64_t>());
    tl.slices.push_back({w, start, end, heatHex(0.2 + 0.8 * (max_cost > 0 ? cost_us / max_cost : 0.0)), title});
  }
  for (double b : busy) tl.row_notes.push_back(percent(b / span) + " busy");
  charts.emplace_back("timeline", svg::timeline(tl));
  return charts;
}

}  // namespace tileshade::cli
