// tests/test_lights_json_limits.cpp — the lights reader's parse-time limits and escaped messages.
#include <string>

#include <catch2/catch.hpp>

#include "scene/lights.h"

using namespace tileshade;

namespace {

std::string reject(const std::string& text) {
  LightList l;
  std::string err;
  const bool ok = parseLightsJson(text, "lights.json", &l, &err);
  CHECK_FALSE(ok);
  return err;
}

const char* kPoint = R"({"type": "point", "position": [0, 0, 0], "color": [1, 1, 1], "intensity": 1, "radius": 5)";

}  // namespace

TEST_CASE("lights JSON caps the fields of one object while parsing (80,000 unique keys)", "[formats]") {
  std::string text = std::string("{\"lights\": [") + kPoint;
  for (int i = 0; i < 80000; ++i) text += ", \"k" + std::to_string(i) + "\": 0";
  text += "}]}";
  CHECK_THAT(reject(text), Catch::Contains("lights.json: light 0: more than 64 fields in one object"));
}

TEST_CASE("lights JSON counts lights while parsing and stops at the limit (8 million {})", "[formats]") {
  std::string text = "{\"lights\": [{}";
  text.reserve(size_t(24) << 20);
  for (int i = 1; i < 8 * 1000 * 1000; ++i) text += ",{}";
  text += "]}";
  // The count error, not the value cap: the parse stopped at light 65537.
  CHECK_THAT(reject(text), Catch::Contains("lights.json: too many lights: more than 65536"));
}

TEST_CASE("lights JSON caps the elements of an array other than the light list", "[formats]") {
  std::string text = std::string("{\"lights\": [") + kPoint + ", \"clip_planes\": [[]";
  for (int i = 0; i < 1000; ++i) text += ",[]";
  text += "]}]}";
  CHECK_THAT(reject(text), Catch::Contains("light 0: more than 64 elements in one array"));
}

TEST_CASE("lights JSON rejects a NUL byte instead of ignoring the text after it", "[formats]") {
  std::string text = "{\"lights\": []}";
  text.push_back('\0');
  text += "{\"lights\": [\"ignored\"]}";
  CHECK_THAT(reject(text), Catch::Contains("lights.json: not a lights file: NUL byte at byte 14"));
  std::string inside = "{\"lights\": [";
  inside.push_back('\0');
  inside += "]}";
  CHECK_THAT(reject(inside), Catch::Contains("NUL byte at byte 12"));
}

TEST_CASE("lights JSON escapes key names and values from the file in its messages", "[formats]") {
  // An unknown field whose name carries a terminal escape sequence (ESC [ 3 1 m).
  const std::string bad_key = std::string("{\"lights\": [") + kPoint + ", \"\\u001b[31mred\": 1}]}";
  const std::string err = reject(bad_key);
  CHECK(err.find('\x1b') == std::string::npos);
  CHECK_THAT(err, Catch::Contains("field '\\x1b[31mred': unknown field"));
  // A duplicate field, and an unknown light type whose value holds ESC and a UTF-8 C1 control (CSI).
  const std::string dup = std::string("{\"lights\": [") + kPoint + ", \"\\u001bx\": 1, \"\\u001bx\": 2}]}";
  CHECK_THAT(reject(dup), Catch::Contains("field '\\x1bx': appears twice"));
  const std::string bad_type = R"({"lights": [{"type": "\u001b]0;t\u009b"}]})";
  const std::string type_err = reject(bad_type);
  CHECK(type_err.find('\x1b') == std::string::npos);
  CHECK(type_err.find("\xc2\x9b") == std::string::npos);
  CHECK_THAT(type_err, Catch::Contains("unknown light type"));
  // Raw bytes quoted back by the JSON parser's own message (here a UTF-8 CSI) are escaped too.
  const std::string raw = "{\"lights\": [\xc2\x9b" "2J]}";
  const std::string raw_err = reject(raw);
  CHECK(raw_err.find("\xc2") == std::string::npos);
  CHECK(raw_err.find("\x9b") == std::string::npos);
  CHECK_THAT(raw_err, Catch::Contains("not valid JSON") && Catch::Contains("\\xc2"));
}

TEST_CASE("lights JSON still accepts a light with every field", "[formats]") {
  const std::string text = R"({"lights": [{"type": "spot", "position": [0, 1, 2], "direction": [0, 0, -1],
      "inner_angle_deg": 10, "outer_angle_deg": 30, "color": [1, 1, 1], "intensity": 2, "radius": 5,
      "diffuse_only": false, "clip_planes": [[0, 0, 1, 0], [0, 1, 0, 0], [1, 0, 0, 0], [0, 0, -1, 9]],
      "stencil_mask": 3}]})";
  LightList l;
  std::string err;
  REQUIRE(parseLightsJson(text, "lights.json", &l, &err));
  REQUIRE(l.lights.size() == 1);
  CHECK(l.lights[0].num_clip_planes == 4);
  CHECK(l.lights[0].stencil_mask == 3);
}
