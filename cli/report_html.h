// cli/report_html.h — the self-contained HTML report: the page (cli/report_page.{html,css,js},
// embedded at build time) with the frame's data inlined. No network, no external resource.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace tileshade::cli {

/// The whole page for reportData(), with `charts` (report_charts.h: name, SVG) put at the page's
/// <!--@CHART:name@--> markers. False with *err only when the data cannot be inlined.
bool reportHtml(const nlohmann::json& data, const std::vector<std::pair<std::string, std::string>>& charts,
                std::string* html, std::string* err);

}  // namespace tileshade::cli
