// tests/test_lights_json.cpp — lights JSON: exact round trip, defaults, and every rejection class.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "scene/lights.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const char* const kAllTypes = R"({ "lights": [
  { "type": "point", "position": [1.5, -2, 3e2], "color": [1, 0.5, 0.25], "intensity": 2.5, "radius": 5,
    "diffuse_only": true, "clip_planes": [[0, 1, 0, -0.5], [0.1, 0.2, 0.3, 0.4]], "stencil_mask": 12 },
  { "type": "spot", "position": [0, 10, 0], "direction": [0, -2, 0], "inner_angle_deg": 20,
    "outer_angle_deg": 30.5, "color": [0.9, 0.8, 0.7], "intensity": 100, "radius": 12.125,
    "clip_planes": [[1, 0, 0, 0]], "stencil_mask": 255 },
  { "type": "line", "start": [-1, 0.1, 0.3333333333333333], "end": [4, 5, 6], "color": [0, 0, 1],
    "intensity": 0.001, "radius": 4 }
] })";

json point() {
  return json::parse(R"({"type": "point", "position": [0, 0, 0], "color": [1, 1, 1], "intensity": 1, "radius": 5})");
}
json spot() {
  return json::parse(R"({"type": "spot", "position": [0, 0, 0], "direction": [0, 0, -1], "inner_angle_deg": 10,
                         "outer_angle_deg": 20, "color": [1, 1, 1], "intensity": 1, "radius": 5})");
}
json line() {
  return json::parse(R"({"type": "line", "start": [0, 0, 0], "end": [1, 0, 0], "color": [1, 1, 1], "intensity": 1,
                         "radius": 5})");
}

/// A document whose light `index` is `bad` and whose other lights are valid points.
std::string docWith(const json& bad, int index = 2) {
  json arr = json::array();
  for (int i = 0; i < 4; ++i) arr.push_back(i == index ? bad : point());
  return json{{"lights", arr}}.dump();
}

/// Parses text that must be rejected; returns the message.
std::string reject(const std::string& text) {
  LightList l;
  std::string err;
  CHECK_FALSE(parseLightsJson(text, "lights.json", &l, &err));
  CHECK_THAT(err, Catch::StartsWith("lights.json: "));
  return err;
}

bool same(const Light& a, const Light& b) {
  bool eq = a.type == b.type && a.position == b.position && a.color == b.color && a.intensity == b.intensity &&
            a.radius == b.radius && a.diffuse_only == b.diffuse_only && a.num_clip_planes == b.num_clip_planes &&
            a.stencil_mask == b.stencil_mask;
  if (a.type == LightType::Line) eq = eq && a.end == b.end;
  if (a.type == LightType::Spot)
    eq = eq && a.direction == b.direction && a.inner_angle_deg == b.inner_angle_deg &&
         a.outer_angle_deg == b.outer_angle_deg;
  for (int p = 0; p < a.num_clip_planes && eq; ++p) eq = a.clip_planes[p] == b.clip_planes[p];
  return eq;
}

}  // namespace

TEST_CASE("lights JSON reads all three types with their fields as written", "[formats]") {
  LightList l;
  std::string err;
  REQUIRE(parseLightsJson(kAllTypes, "all.json", &l, &err));
  REQUIRE(l.lights.size() == 3);
  const Light& p = l.lights[0];
  CHECK(p.type == LightType::Point);
  CHECK(p.position == glm::dvec3(1.5, -2, 300));
  CHECK(p.color == glm::dvec3(1, 0.5, 0.25));
  CHECK(p.diffuse_only);
  REQUIRE(p.num_clip_planes == 2);
  CHECK(p.clip_planes[1] == glm::dvec4(0.1, 0.2, 0.3, 0.4));
  CHECK(p.stencil_mask == 12);
  const Light& s = l.lights[1];
  CHECK(s.type == LightType::Spot);
  CHECK(s.direction == glm::dvec3(0, -1, 0));  // normalised
  CHECK(s.outer_angle_deg == 30.5);
  CHECK_FALSE(s.diffuse_only);
  CHECK(s.stencil_mask == 255);
  const Light& ln = l.lights[2];
  CHECK(ln.type == LightType::Line);
  CHECK(ln.position.z == 0.3333333333333333);
  CHECK(ln.end == glm::dvec3(4, 5, 6));
  CHECK(ln.num_clip_planes == 0);  // defaults
  CHECK(ln.stencil_mask == 0);
  CHECK_FALSE(ln.diffuse_only);
}

TEST_CASE("lights JSON writer output reads back to exactly the same lights", "[formats]") {
  LightList a;
  std::string err;
  REQUIRE(parseLightsJson(kAllTypes, "all.json", &a, &err));
  a.lights[1].direction = glm::normalize(glm::dvec3(1, 2, -2.5));  // not a round number
  a.lights[2].intensity = 0.1 + 0.2;                              // 0.30000000000000004
  const std::string dir = test::scratchDir("lights_roundtrip");
  REQUIRE(writeLightsJson(dir + "/l.json", a, &err));
  LightList b;
  REQUIRE(readLightsJson(dir + "/l.json", &b, &err));
  REQUIRE(b.lights.size() == a.lights.size());
  for (size_t i = 0; i < a.lights.size(); ++i) CHECK(same(a.lights[i], b.lights[i]));
  CHECK(b.lights[2].intensity == 0.1 + 0.2);
  // Every field is written, including the optional ones at their defaults.
  const json doc = json::parse(lightsToJson(a));
  CHECK(doc["lights"][2].contains("diffuse_only"));
  CHECK(doc["lights"][2]["clip_planes"].is_array());
  CHECK(doc["lights"][2]["stencil_mask"] == 0);
}

TEST_CASE("lights JSON accepts an inner angle larger than the outer angle", "[formats]") {
  json s = spot();
  s["inner_angle_deg"] = 40;
  s["outer_angle_deg"] = 30;
  LightList l;
  std::string err;
  REQUIRE(parseLightsJson(docWith(s), "lights.json", &l, &err));
  CHECK(l.lights[2].inner_angle_deg == 40);
}

TEST_CASE("lights JSON rejects text that is not JSON with the byte position", "[formats]") {
  const std::string err = reject(R"({"lights": [ {"type": "point",, } ]})");
  CHECK_THAT(err, Catch::Contains("not valid JSON") && Catch::Contains("at byte 31"));
}

TEST_CASE("lights JSON rejects a top level that is not an object", "[formats]") {
  CHECK_THAT(reject("[1, 2]"), Catch::Contains("top level must be an object"));
}

TEST_CASE("lights JSON rejects a document without a lights array", "[formats]") {
  CHECK_THAT(reject("{}"), Catch::Contains("missing field 'lights'"));
  CHECK_THAT(reject(R"({"lights": {}})"), Catch::Contains("field 'lights' must be an array"));
}

TEST_CASE("lights JSON rejects a light that is not an object", "[formats]") {
  CHECK_THAT(reject(R"({"lights": [3]})"), Catch::Contains("light 0: must be an object"));
}

TEST_CASE("lights JSON rejects an unknown light type", "[formats]") {
  json p = point();
  p["type"] = "area";
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'type': unknown light type \"area\""));
}

TEST_CASE("lights JSON rejects a missing required field", "[formats]") {
  json p = point();
  p.erase("radius");
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'radius': missing"));
  json s = spot();
  s.erase("outer_angle_deg");
  CHECK_THAT(reject(docWith(s, 1)), Catch::Contains("light 1: field 'outer_angle_deg': missing"));
  json l = line();
  l.erase("end");
  CHECK_THAT(reject(docWith(l, 0)), Catch::Contains("light 0: field 'end': missing"));
}

TEST_CASE("lights JSON rejects a string where a number is expected", "[formats]") {
  json p = point();
  p["intensity"] = "bright";
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'intensity': must be a number (got \"bright\")"));
  p = point();
  p["color"] = json::array({1, "red", 1});
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'color': element 1 must be a number"));
}

TEST_CASE("lights JSON rejects an array of the wrong length", "[formats]") {
  json p = point();
  p["position"] = json::array({1, 2});
  CHECK_THAT(reject(docWith(p)),
             Catch::Contains("light 2: field 'position': must be an array of 3 numbers (got an array of 2)"));
}

TEST_CASE("lights JSON rejects numbers that overflow to infinity", "[formats]") {
  const std::string text = R"({"lights": [{"type": "point", "position": [0, 0, 0], "color": [1, 1, 1],
                              "intensity": 1e999, "radius": 5}]})";
  CHECK_THAT(reject(text), Catch::Contains("light 0: field 'intensity': must be finite"));
}

TEST_CASE("lights JSON rejects coordinates beyond kMaxCoordinate", "[formats]") {
  json l = line();
  l["end"] = json::array({0, -2e9, 0});
  CHECK_THAT(reject(docWith(l)), Catch::Contains("light 2: field 'end': element 1 must be >= -1000000000"));
}

TEST_CASE("lights JSON rejects a negative radius", "[formats]") {
  json p = point();
  p["radius"] = -2;
  CHECK_THAT(reject(docWith(p, 3)), Catch::Contains("lights.json: light 3: field 'radius': must be >= 0 (got -2)"));
}

TEST_CASE("lights JSON rejects a negative intensity", "[formats]") {
  json p = point();
  p["intensity"] = -0.5;
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'intensity': must be >= 0 (got -0.5)"));
}

TEST_CASE("lights JSON rejects a radius above kMaxLightRadius", "[formats]") {
  json p = point();
  p["radius"] = 2e6;
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'radius': must be <= 1000000"));
}

TEST_CASE("lights JSON rejects an intensity above kMaxLightIntensity", "[formats]") {
  json p = point();
  p["intensity"] = 1e9;
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'intensity': must be <= 100000000"));
}

TEST_CASE("lights JSON rejects a negative colour component", "[formats]") {
  json p = point();
  p["color"] = json::array({1, 1, -0.25});
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'color': element 2 must be >= 0 (got -0.25)"));
}

TEST_CASE("lights JSON rejects a zero-length spot direction", "[formats]") {
  json s = spot();
  s["direction"] = json::array({0, 0, 0});
  CHECK_THAT(reject(docWith(s)), Catch::Contains("light 2: field 'direction': must not be zero-length"));
}

TEST_CASE("lights JSON normalises a spot direction, even a tiny one", "[formats]") {
  json s = spot();
  s["direction"] = json::array({3e-310, 0, -4e-310});  // subnormal components
  LightList l;
  std::string err;
  REQUIRE(parseLightsJson(docWith(s), "lights.json", &l, &err));
  CHECK(l.lights[2].direction.x == Approx(0.6).epsilon(1e-12));
  CHECK(l.lights[2].direction.z == Approx(-0.8).epsilon(1e-12));
}

TEST_CASE("lights JSON rejects spot angles outside 0..180 degrees", "[formats]") {
  json s = spot();
  s["outer_angle_deg"] = 181;
  CHECK_THAT(reject(docWith(s)), Catch::Contains("light 2: field 'outer_angle_deg': must be <= 180 (got 181)"));
  s = spot();
  s["inner_angle_deg"] = -1;
  CHECK_THAT(reject(docWith(s)), Catch::Contains("light 2: field 'inner_angle_deg': must be >= 0 (got -1)"));
}

TEST_CASE("lights JSON rejects more than four clip planes", "[formats]") {
  json p = point();
  p["clip_planes"] = json::array();
  for (int i = 0; i < 5; ++i) p["clip_planes"].push_back(json::array({1, 0, 0, i}));
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'clip_planes': at most 4 planes (got 5)"));
}

TEST_CASE("lights JSON rejects a clip plane with a zero normal", "[formats]") {
  json p = point();
  p["clip_planes"] = json::array({json::array({1, 0, 0, 0}), json::array({0, 0, 0, 1})});
  CHECK_THAT(reject(docWith(p)),
             Catch::Contains("light 2: field 'clip_planes': plane 1: normal (a, b, c) must not be zero"));
}

TEST_CASE("lights JSON rejects a stencil mask that is not an integer in 0..255", "[formats]") {
  for (const json& bad : {json(256), json(-1), json(3.5), json("1"), json(true)}) {
    json p = point();
    p["stencil_mask"] = bad;
    CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'stencil_mask': must be an integer in 0..255"));
  }
}

TEST_CASE("lights JSON rejects diffuse_only that is not a boolean", "[formats]") {
  json p = point();
  p["diffuse_only"] = 1;
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'diffuse_only': must be true or false (got 1)"));
}

TEST_CASE("lights JSON rejects more than kMaxLights lights", "[formats]") {
  std::string text = "{\"lights\": [";
  for (size_t i = 0; i <= kMaxLights; ++i) text += i ? ",{}" : "{}";
  text += "]}";
  CHECK_THAT(reject(text), Catch::Contains("too many lights: more than 65536"));
}

TEST_CASE("lights JSON rejects unknown fields by name", "[formats]") {
  json p = point();
  p["radious"] = 5;
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'radious': unknown field"));
  p = point();
  p["direction"] = json::array({0, 0, 1});  // a spot field on a point light
  CHECK_THAT(reject(docWith(p)), Catch::Contains("light 2: field 'direction': not a field of a point light"));
  CHECK_THAT(reject(R"({"lights": [], "light": []})"), Catch::Contains("unknown top-level field 'light'"));
}

TEST_CASE("lights JSON rejects absurdly deep nesting without recursing", "[formats]") {
  const std::string text = "{\"lights\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  CHECK_THAT(reject(text), Catch::Contains("nesting deeper than"));
}

TEST_CASE("lights JSON reader refuses a file above the size cap", "[formats]") {
  const std::string path = test::scratchDir("lights_big") + "/big.json";
  std::ofstream(path).close();
  fs::resize_file(path, (size_t(64) << 20) + 1);  // sparse, cheap
  LightList l;
  std::string err;
  CHECK_FALSE(readLightsJson(path, &l, &err));
  CHECK_THAT(err, Catch::Contains(path) && Catch::Contains("too large"));
}

TEST_CASE("lights JSON reader names a missing file", "[formats]") {
  const std::string path = test::scratchDir("lights_missing") + "/none.json";
  LightList l;
  std::string err;
  CHECK_FALSE(readLightsJson(path, &l, &err));
  CHECK_THAT(err, Catch::StartsWith(path + ": ") && Catch::Contains("No such file"));
}

TEST_CASE("lights JSON writer refuses non-finite lights and leaves no file", "[formats]") {
  const std::string dir = test::scratchDir("lights_write_bad");
  LightList l;
  l.lights.resize(1);
  l.lights[0].intensity = std::nan("");
  std::string err;
  CHECK_FALSE(writeLightsJson(dir + "/l.json", l, &err));
  CHECK_THAT(err, Catch::Contains(dir + "/l.json") && Catch::Contains("intensity"));
  CHECK(fs::is_empty(dir));
}

TEST_CASE("lights JSON rejects a field given twice in one light", "[formats]") {
  const std::string text = R"({"lights": [{"type": "point", "position": [0, 0, 0], "color": [1, 1, 1],
                              "intensity": 1, "radius": 5, "radius": 50}]})";
  CHECK_THAT(reject(text), Catch::Contains("light 0: field 'radius': appears twice"));
}
