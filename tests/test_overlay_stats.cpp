// tests/test_overlay_stats.cpp — overlay_stats.def is the one list of overlay statistics: the
// struct, the --stats JSON and docs/overlay_runtime.md follow it.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <vector>

#include "overlay_runtime/stats_json.h"

using namespace tileshade;

TEST_CASE("every overlay statistic is in the struct, the JSON and the docs", "[overlay]") {
  std::vector<std::string> names;
  OverlayStats numbered;
  uint64_t next = 1;
#define OVERLAY_COUNTER(Name, Desc) names.push_back(#Name), numbered.Name = next++;
#include "overlay_runtime/overlay_stats.def"
  REQUIRE(names.size() == 12);  // hits .. resident_high_water (the .def's rows)

  FrameStats fs;
  fs.overlay = numbered;
  fs.overlay_per_worker = {numbered};
  const nlohmann::json total = frameStatsToJson(fs)["overlay_cache"]["total"];
  // Each field under its own name with its own value; nothing else but the derived hit rate.
  for (size_t i = 0; i < names.size(); ++i) {
    INFO(names[i]);
    REQUIRE(total.contains(names[i]));
    CHECK(total[names[i]].get<uint64_t>() == i + 1);
  }
  CHECK(total.size() == names.size() + 1);
  CHECK(total["hit_rate"].get<double>() == Approx(1.0 / 3.0));  // hits 1, misses 2

  std::ifstream f(std::string(TILESHADE_SOURCE_DIR) + "/docs/overlay_runtime.md");
  std::stringstream docs;
  docs << f.rdbuf();
  for (const std::string& n : names) {
    INFO(n);
    CHECK(docs.str().find("`" + n + "`") != std::string::npos);
  }
}

TEST_CASE("summing overlay statistics adds counters and keeps the largest high-water mark", "[overlay]") {
  OverlayStats a, b;
  a.hits = 3, b.hits = 4;
  a.strict_violations = 0, b.strict_violations = 2;
  b.last_strict_key = 0x0241;
  a.resident_high_water = 900, b.resident_high_water = 500;
  a.add(b);
  CHECK(a.hits == 7);
  CHECK(a.strict_violations == 2);
  CHECK(a.last_strict_key == 0x0241);
  CHECK(a.resident_high_water == 900);
}
