// tests/test_report_browser.cpp — the HTML report opened in real headless Chromium: no console
// error, no network request, one legend row per key, and the overlay colours on screen.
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

std::string chromium(const std::string& args, const std::string& log) {
  return std::string("timeout 120 ") + kChromium +
         " --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions --disable-sync"
         " --disable-background-networking --disable-component-update --enable-logging=stderr --v=0"
         " --window-size=1800,1400 --hide-scrollbars --virtual-time-budget=8000 " + args + " 2>" + log;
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
  REQUIRE(run(chromium("--dump-dom file://" + rep.html, log) + " > " + dom_path) == 0);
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
  REQUIRE(run(chromium("--screenshot=" + shot + " 'file://" + rep.html + "#view=key&opacity=100&numbers=0'", rep.dir + "/shot.log")) == 0);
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
  REQUIRE(run(chromium("--screenshot=" + plain + " 'file://" + rep.html + "#view=none'", rep.dir + "/plain.log")) == 0);
  const Rgba im2 = readPng(plain);
  std::set<uint32_t> plain_colours;
  for (size_t i = 0; i + 3 < im2.px.size(); i += 4) plain_colours.insert(uint32_t(im2.px[i]) << 16 | uint32_t(im2.px[i + 1]) << 8 | im2.px[i + 2]);
  const uint32_t top = uint32_t(std::stoul(data["keys"][0]["colour"].get<std::string>().substr(1), nullptr, 16));
  uint64_t top_plain = 0;
  for (size_t i = 0; i + 3 < im2.px.size(); i += 4) top_plain += (uint32_t(im2.px[i]) << 16 | uint32_t(im2.px[i + 1]) << 8 | im2.px[i + 2]) == top;
  CHECK(top_plain < seen[top] / 10);
}
