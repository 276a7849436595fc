// cli/report_charts.h — the report's charts as inline SVG written here (not drawn by the page's script).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace tileshade::cli {

/// (placeholder name, SVG markup) for the page's <!--@CHART:name@--> markers: "funnel" (the culling
/// funnel, log bars), "keys" (key frequency: share of subtiles and of shading), "histograms" (lights
/// per tile, per shaded subtile and, with per-pixel counts, per lit pixel), "cost" (tile cost
/// histogram) and "timeline" (tiles per worker). `d` is reportData()'s document.
std::vector<std::pair<std::string, std::string>> reportCharts(const nlohmann::json& d, std::span<const uint16_t> pixel_lights);

}  // namespace tileshade::cli
