// tests/test_report_browser.cpp — the HTML report opened in real headless Chromium: no console
// error, no network request, one legend row per key, and the overlay colours on screen.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <png.h>

#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

namespace {

const char* const kChromium = "/usr/bin/chromium";

bool haveChromium() {
  struct stat st;
  return stat(kChromium, &st) == 0;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Runs headless Chromium with ARGS (stderr to LOG, stdout to STDOUT_PATH when given) in its own
// throw-away profile, so a run leaves nothing in the home directory or in /tmp.
int runChromium(const std::string& args, const std::string& log, const std::string& stdout_path = "") {
  const ::test::TempDir home("ts-chromium");
  if (!home.ok()) return -1;
  return run("TMPDIR='" + home.path() + "' timeout 120 " + kChromium + " --user-data-dir='" + home.path() + "'" +
             " --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions --disable-sync"
             " --disable-background-networking --disable-component-update --enable-logging=stderr --v=0"
             " --window-size=1800,1400 --hide-scrollbars --virtual-time-budget=8000 " + args + " 2>" + log +
             (stdout_path.empty() ? "" : " > " + stdout_path));
}

struct Rgba {
  int w = 0, h = 0;
  std::vector<uint8_t> px;
};

Rgba readPng(const std::string& path) {
  Rgba out;
  png_image im{};
  im.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&im, path.c_str()));
  im.format = PNG_FORMAT_RGBA;
  out.w = int(im.width);
  out.h = int(im.height);
  out.px.resize(PNG_IMAGE_SIZE(im));
  REQUIRE(png_image_finish_read(&im, nullptr, out.px.data(), 0, nullptr));
  return out;
}

/// The report of a small default scene, rendered once by the real executable.
struct Report {
  std::string dir, html;
  nlohmann::json stats;
};
const Report& report() {
  static const Report r = [] {
    Report rep;
    rep.dir = tileshade::test::scratchDir("report_browser");
    rep.html = rep.dir + "/report.html";
    const std::string cmd = std::string(TILESHADE_EXECUTABLE) + " render --scene default --width 448 --height 256 --workers 2" +
                            " --out " + rep.dir + "/f.exr --stats " + rep.dir + "/s.json --report " + rep.html +
                            " --validate-culling > " + rep.dir + "/render.log 2>&1";
    REQUIRE(run(cmd) == 0);
    rep.stats = nlohmann::json::parse(slurp(rep.dir + "/s.json"));
    return rep;
  }();
  return r;
}

}  // namespace

TEST_CASE("report: loads in headless Chromium with no console error, no network request, a legend row per key", "[report][browser]") {
  if (!haveChromium()) {
    WARN("SKIPPED: /usr/bin/chromium is absent (scripts/install_deps.sh installs it)");
    return;
  }
  const Report& rep = report();
  const std::string html = slurp(rep.html);
  CHECK(html.find("src=\"http") == std::string::npos);
  CHECK(html.find("href=\"http") == std::string::npos);
  CHECK(html.find("url(http") == std::string::npos);
  const std::string log = rep.dir + "/dom.log", dom_path = rep.dir + "/dom.html";
  REQUIRE(runChromium("--dump-dom file://" + rep.html, log, dom_path) == 0);
  const std::string dom = slurp(dom_path), console = slurp(log);
  INFO("chromium log:\n" << console);
  // The page's own status element: its script ran to the end, caught no error, loaded no resource.
  CHECK(dom.find("data-ready=\"1\"") != std::string::npos);
  CHECK(dom.find("data-errors=\"0\"") != std::string::npos);
  CHECK(dom.find("data-resources=\"0\"") != std::string::npos);
  CHECK(console.find("Uncaught") == std::string::npos);
  CHECK(console.find("Refused to") == std::string::npos);  // the CSP would name any blocked load
  CHECK(std::regex_search(console, std::regex("CONSOLE.*(rror|arning)")) == false);
  // One row per key in the legend table.
  const size_t begin = dom.find("<table id=\"legend\">");
  REQUIRE(begin != std::string::npos);
  const std::string legend = dom.substr(begin, dom.find("</table>", begin) - begin);
  size_t rows = 0;
  for (size_t at = legend.find("class=\"data-row\""); at != std::string::npos; at = legend.find("class=\"data-row\"", at + 1)) ++rows;
  CHECK(rows == rep.stats["distinct_keys"].get<size_t>());
  CHECK(rows == rep.stats["permutations"].size());
  for (const auto& k : rep.stats["permutations"]) CHECK(legend.find(">" + k["key"].get<std::string>() + "<") != std::string::npos);
}

TEST_CASE("report: a screenshot of the key view shows every frequent key's overlay colour", "[report][browser]") {
  if (!haveChromium()) {
    WARN("SKIPPED: /usr/bin/chromium is absent (scripts/install_deps.sh installs it)");
    return;
  }
  const Report& rep = report();
  // The key colours the page declares, and how many subtiles each covers (from the stats).
  const std::string html = slurp(rep.html);
  const std::string open_tag = "<script type=\"application/json\" id=\"data\">";
  REQUIRE(html.find(open_tag) != std::string::npos);
  const size_t a = html.find(open_tag) + open_tag.size();
  const nlohmann::json data = nlohmann::json::parse(html.substr(a, html.find("</script>", a) - a));
  std::map<std::string, uint64_t> subtiles;
  for (const auto& k : rep.stats["permutations"]) subtiles[k["key"]] = k["subtile_passes"];
  const std::string shot = rep.dir + "/shot.png";
  REQUIRE(runChromium("--screenshot=" + shot + " 'file://" + rep.html + "#view=key&opacity=100&numbers=0'", rep.dir + "/shot.log") == 0);
  const Rgba im = readPng(shot);
  std::map<uint32_t, uint64_t> seen;
  for (size_t i = 0; i + 3 < im.px.size(); i += 4) ++seen[uint32_t(im.px[i]) << 16 | uint32_t(im.px[i + 1]) << 8 | im.px[i + 2]];
  int checked = 0;
  for (const auto& k : data["keys"]) {
    const uint64_t n = subtiles[k["id"]];
    if (n < 3) continue;  // tiny keys may share a colour band with a neighbour's antialiasing
    const uint32_t c = uint32_t(std::stoul(k["colour"].get<std::string>().substr(1), nullptr, 16));
    INFO("key " << k["id"] << " colour " << k["colour"] << " subtiles " << n);
    // At the page's 1:1 scale a full subtile is 512 pixels; edge subtiles can be smaller.
    CHECK(seen[c] >= n * 256);
    ++checked;
  }
  CHECK(checked >= 5);
  // The frame itself must not show the overlay colours without the overlay: view "none".
  const std::string plain = rep.dir + "/plain.png";
  REQUIRE(runChromium("--screenshot=" + plain + " 'file://" + rep.html + "#view=none'", rep.dir + "/plain.log") == 0);
  const Rgba im2 = readPng(plain);
  std::set<uint32_t> plain_colours;
  for (size_t i = 0; i + 3 < im2.px.size(); i += 4) plain_colours.insert(uint32_t(im2.px[i]) << 16 | uint32_t(im2.px[i + 1]) << 8 | im2.px[i + 2]);
  const uint32_t top = uint32_t(std::stoul(data["keys"][0]["colour"].get<std::string>().substr(1), nullptr, 16));
  uint64_t top_plain = 0;
  for (size_t i = 0; i + 3 < im2.px.size(); i += 4) top_plain += (uint32_t(im2.px[i]) << 16 | uint32_t(im2.px[i + 1]) << 8 | im2.px[i + 2]) == top;
  CHECK(top_plain < seen[top] / 10);
}

TEST_CASE("report: its charts are inline SVG written by the program and laid out at their declared size", "[report][browser]") {
  const Report& rep = report();
  const std::string html = slurp(rep.html);
  // In the file itself (before any script runs): one SVG per chart, none drawn as a raster.
  const std::string open_tag = "<script type=\"application/json\" id=\"data\">";
  const size_t a = html.find(open_tag) + open_tag.size();
  const nlohmann::json data = nlohmann::json::parse(html.substr(a, html.find("</script>", a) - a));
  const std::vector<std::string> ids = {"chart-keys", "chart-funnel", "chart-tile-lights", "chart-subtile-lights",
                                        "chart-pixel-lights", "chart-tile-cost", "timeline-svg"};
  std::map<std::string, std::pair<int, int>> declared;
  for (const std::string& id : ids) {
    const std::regex svg_open("<svg [^>]*id=\"" + id + "\" width=\"([0-9.]+)\" height=\"([0-9.]+)\"");
    std::smatch m;
    INFO("chart " << id);
    REQUIRE(std::regex_search(html, m, svg_open));
    declared[id] = {int(std::lround(std::stod(m[1]))), int(std::lround(std::stod(m[2])))};
  }
  CHECK(html.find("<!--@CHART") == std::string::npos);  // every marker was filled
  // The timeline: one slice per shaded tile; the key chart: one bar per key (up to 24, then "N more").
  size_t shaded_tiles = 0;
  for (const auto& t : data["tiles"]) shaded_tiles += t["worker"].get<int>() >= 0;
  const size_t tl = html.find("id=\"timeline-svg\"");
  const std::string timeline = html.substr(tl, html.find("</svg>", tl) - tl);
  size_t slices = 0;
  for (size_t at = timeline.find("class=\"tile-slice\""); at != std::string::npos; at = timeline.find("class=\"tile-slice\"", at + 1)) ++slices;
  CHECK(slices == shaded_tiles);
  const size_t kc = html.find("id=\"chart-keys\"");
  const std::string keys = html.substr(kc, html.find("</svg>", kc) - kc);
  size_t bars = 0;
  for (size_t at = keys.find("class=\"bar\""); at != std::string::npos; at = keys.find("class=\"bar\"", at + 1)) ++bars;
  const size_t nkeys = data["keys"].size();
  CHECK(bars == (nkeys <= 24 ? nkeys : 25));
  CHECK(keys.find(data["keys"][0]["colour"].get<std::string>()) != std::string::npos);

  if (!haveChromium()) {
    WARN("SKIPPED: /usr/bin/chromium is absent (scripts/install_deps.sh installs it)");
    return;
  }
  // In the browser: each chart is in the DOM with the size it declares (the page reports
  // "id:width:height" for every svg.chart after layout).
  const std::string dom_path = rep.dir + "/charts_dom.html";
  REQUIRE(runChromium("--dump-dom file://" + rep.html, rep.dir + "/charts.log", dom_path) == 0);
  const std::string dom = slurp(dom_path);
  std::smatch m;
  REQUIRE(std::regex_search(dom, m, std::regex("data-charts=\"([^\"]*)\"")));
  std::map<std::string, std::pair<int, int>> laid_out;
  std::istringstream in(m[1].str());
  for (std::string item; in >> item;) {
    const size_t c1 = item.find(':'), c2 = item.rfind(':');
    laid_out[item.substr(0, c1)] = {std::stoi(item.substr(c1 + 1, c2 - c1 - 1)), std::stoi(item.substr(c2 + 1))};
  }
  for (const std::string& id : ids) {
    INFO("chart " << id);
    REQUIRE(laid_out.count(id) == 1);
    CHECK(laid_out[id].first > 100);
    CHECK(laid_out[id].second > 50);
    CHECK(laid_out[id] == declared[id]);
  }
}

TEST_CASE("report: its header says which optimisations were switched off and how much of the frame the recorder's passes took", "[report][browser]") {
  if (!haveChromium()) {
    WARN("SKIPPED: /usr/bin/chromium is absent (scripts/install_deps.sh installs it)");
    return;
  }
  const std::string dir = tileshade::test::scratchDir("report_header");
  const std::string html = dir + "/report.html";
  REQUIRE(run(std::string(TILESHADE_EXECUTABLE) + " render --scene default --width 160 --height 96 --mode uber" +
              " --disable lobe-skip,lut --out " + dir + "/f.exr --report " + html + " > " + dir + "/render.log 2>&1") == 0);
  REQUIRE(runChromium("--dump-dom file://" + html, dir + "/dom.log", dir + "/dom.html") == 0);
  const std::string dom = slurp(dir + "/dom.html");
  const size_t at = dom.find("id=\"meta\"");
  REQUIRE(at != std::string::npos);
  const std::string meta = dom.substr(at, dom.find('<', at) - at);
  INFO(meta);
  CHECK(meta.find("switched off: lut, lobe-skip") != std::string::npos);  // the table's order
  CHECK(meta.find("ms of it the recorder's per-pixel passes") != std::string::npos);
}
