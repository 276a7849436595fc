// scene/lights_json.cpp — fully validating lights JSON reader (SPEC 3.2) and round-trip writer.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

#include "command_line/closest_name.h"
#include "scene/atomic_file.h"
#include "scene/lights.h"
#include "scene/printable_text.h"

namespace tileshade {

namespace {
struct LightTypeRow {
  LightType type;
  const char* json;
};
constexpr LightTypeRow kLightTypes[] = {
#define TS_LIGHT_TYPE(Name, UPPER, Id, Feature, json, Desc) {LightType::Name, #json},
#include "master_shader/light_types.def"
};

/// "\"point\", \"spot\" or \"line\"" (table order), for error messages.
std::string lightTypeChoices() {
  std::string s;
  const size_t n = std::size(kLightTypes);
  for (size_t i = 0; i < n; ++i)
    s += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string("\"") + kLightTypes[i].json + "\"";
  return s;
}
}  // namespace

const char* lightTypeName(LightType type) {
  for (const LightTypeRow& r : kLightTypes)
    if (r.type == type) return r.json;
  return "unknown";
}

bool parseLightTypeName(std::string_view name, LightType* out) {
  for (const LightTypeRow& r : kLightTypes)
    if (name == r.json) {
      *out = r.type;
      return true;
    }
  return false;
}

namespace {

using nlohmann::json;

constexpr size_t kMaxLightsFileBytes = size_t(64) << 20;
constexpr int kMaxJsonDepth = 16;
/// The largest valid file (kMaxLights spot lights with every field and four clip planes) has
/// 41 values per light, about 2.7 million in all; anything beyond this cap is refused while parsing.
constexpr size_t kMaxJsonValues = 3'000'000;
/// A light has 12 possible fields; no object of a valid file comes near this.
constexpr size_t kMaxKeysPerObject = 64;
/// No array but "lights" holds more than 4 elements in a valid file (a plane, the plane list).
constexpr size_t kMaxArrayElements = 64;

/// Thrown (and caught inside this file) to stop at the first problem found.
struct Invalid {
  std::string message;
};

std::string kindOf(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array of " + std::to_string(v.size());
    case json::value_t::object: return "an object";
    case json::value_t::binary: return "binary data";
    default: return "a number";
  }
}

/// The value as the user wrote it, shortened, for "(got ...)".
std::string shown(const json& v) {
  if (v.is_number_float() && !std::isfinite(v.get<double>()))
    return v.get<double>() > 0 ? "inf (number out of range)" : "-inf (number out of range)";
  if (v.is_array() || v.is_object()) return kindOf(v);
  // ASCII-only dump (control and non-ASCII characters as \uXXXX), then escaped once more.
  std::string s = printableText(v.dump(-1, ' ', true, json::error_handler_t::replace));
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

/// A bound or value in its shortest round-trip form, whole numbers without ".0" ("-2", "1000000").
std::string shownNumber(double d) {
  if (d == std::floor(d) && std::fabs(d) < 1e15) return std::to_string(static_cast<long long>(d));
  return json(d).dump();
}

class LightReader {
 public:
  LightReader(const std::string& name, size_t index, const json& obj) : name_(name), index_(index), obj_(obj) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw Invalid{name_ + ": light " + std::to_string(index_) + ": field '" + printableText(field) + "': " + problem};
  }

  const json* get(const char* field, bool required) const {
    auto it = obj_.find(field);
    if (it == obj_.end()) {
      if (required) fail(field, "missing (required for a " + type_name_ + " light)");
      return nullptr;
    }
    return &*it;
  }

  double number(const char* field, const json& v, const std::string& what = "") const {
    if (!v.is_number()) fail(field, (what.empty() ? "" : what + " ") + "must be a number (got " + shown(v) + ")");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, (what.empty() ? "" : what + " ") + "must be finite (got " + shown(v) + ")");
    return d;
  }

  double scalar(const char* field, double lo, double hi) const {
    const json& v = *get(field, true);
    const double d = number(field, v);
    if (d < lo) fail(field, "must be >= " + shownNumber(lo) + " (got " + shown(v) + ")");
    if (d > hi) fail(field, "must be <= " + shownNumber(hi) + " (got " + shown(v) + ")");
    return d;
  }

  template <int N>
  glm::vec<N, double> vec(const char* field, const json& v, double lo, double hi, const std::string& prefix = "") const {
    if (!v.is_array() || v.size() != N)
      fail(field, prefix + "must be an array of " + std::to_string(N) + " numbers (got " + kindOf(v) + ")");
    glm::vec<N, double> out(0.0);
    for (int i = 0; i < N; ++i) {
      const std::string elem = prefix + "element " + std::to_string(i);
      const double d = number(field, v[size_t(i)], elem);
      if (d < lo) fail(field, elem + " must be >= " + shownNumber(lo) + " (got " + shown(v[size_t(i)]) + ")");
      if (d > hi) fail(field, elem + " must be <= " + shownNumber(hi) + " (got " + shown(v[size_t(i)]) + ")");
      out[i] = d;
    }
    return out;
  }

  Light read() {
    Light L;
    const json* t = get("type", false);
    type_name_ = "";
    if (!t) fail("type", "missing (expected " + lightTypeChoices() + ")");
    if (!t->is_string()) fail("type", "must be a string (got " + shown(*t) + ")");
    const std::string type = t->get<std::string>();
    if (!parseLightTypeName(type, &L.type)) {
      std::vector<std::string> names;
      for (const auto& row : kLightTypes) names.push_back(row.json);
      fail("type", "unknown light type " + shown(*t) + command_line::didYouMean(type, names, "\"", "\"") +
                       " (expected " + lightTypeChoices() + ")");
    }
    type_name_ = type;

    static const char* const common[] = {"type", "color", "intensity", "radius", "diffuse_only", "clip_planes",
                                         "stencil_mask"};
    static const char* const point_f[] = {"position"};
    static const char* const spot_f[] = {"position", "direction", "inner_angle_deg", "outer_angle_deg"};
    static const char* const line_f[] = {"start", "end"};
    static const char* const all_specific[] = {"position", "direction", "inner_angle_deg", "outer_angle_deg",
                                               "start", "end"};
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      const std::string& k = it.key();
      auto in = [&k](auto& list) { return std::find(std::begin(list), std::end(list), k) != std::end(list); };
      if (in(common)) continue;
      if (L.type == LightType::Point && in(point_f)) continue;
      if (L.type == LightType::Spot && in(spot_f)) continue;
      if (L.type == LightType::Line && in(line_f)) continue;
      if (in(all_specific)) fail(k, "not a field of a " + type + " light");
      std::vector<std::string> fields(std::begin(common), std::end(common));
      if (L.type == LightType::Point) fields.insert(fields.end(), std::begin(point_f), std::end(point_f));
      if (L.type == LightType::Spot) fields.insert(fields.end(), std::begin(spot_f), std::end(spot_f));
      if (L.type == LightType::Line) fields.insert(fields.end(), std::begin(line_f), std::end(line_f));
      fail(k, "unknown field" + command_line::didYouMean(k, fields));
    }

    const double C = kMaxCoordinate;
    if (L.type == LightType::Line) {
      L.position = vec<3>("start", *get("start", true), -C, C);
      L.end = vec<3>("end", *get("end", true), -C, C);
    } else {
      L.position = vec<3>("position", *get("position", true), -C, C);
      L.end = L.position;
    }
    if (L.type == LightType::Spot) {
      const glm::dvec3 d = vec<3>("direction", *get("direction", true), -HUGE_VAL, HUGE_VAL);
      if (!normaliseSpotDirection(d, &L.direction)) fail("direction", "must not be zero-length (got [0, 0, 0])");
      L.inner_angle_deg = scalar("inner_angle_deg", 0.0, 180.0);
      L.outer_angle_deg = scalar("outer_angle_deg", 0.0, 180.0);
    }
    L.color = vec<3>("color", *get("color", true), 0.0, kMaxLightIntensity);
    L.intensity = scalar("intensity", 0.0, kMaxLightIntensity);
    L.radius = scalar("radius", 0.0, kMaxLightRadius);

    if (const json* v = get("diffuse_only", false)) {
      if (!v->is_boolean()) fail("diffuse_only", "must be true or false (got " + shown(*v) + ")");
      L.diffuse_only = v->get<bool>();
    }
    if (const json* v = get("clip_planes", false)) {
      if (!v->is_array()) fail("clip_planes", "must be an array of [a, b, c, d] planes (got " + kindOf(*v) + ")");
      if (v->size() > size_t(kMaxClipPlanes))
        fail("clip_planes", "at most " + std::to_string(kMaxClipPlanes) + " planes (got " + std::to_string(v->size()) + ")");
      for (size_t p = 0; p < v->size(); ++p) {
        const std::string prefix = "plane " + std::to_string(p) + ": ";
        const glm::dvec4 pl = vec<4>("clip_planes", (*v)[p], -C, C, prefix);
        if (pl.x == 0.0 && pl.y == 0.0 && pl.z == 0.0) fail("clip_planes", prefix + "normal (a, b, c) must not be zero");
        L.clip_planes[p] = pl;
      }
      L.num_clip_planes = int(v->size());
    }
    if (const json* v = get("stencil_mask", false)) {
      const double d = v->is_number() ? v->get<double>() : -1.0;
      if (!v->is_number() || !(d >= 0.0 && d <= 255.0) || d != std::floor(d))
        fail("stencil_mask", "must be an integer in 0..255 (got " + shown(*v) + ")");
      L.stencil_mask = uint8_t(d);
    }
    return L;
  }

 private:
  const std::string& name_;
  size_t index_;
  const json& obj_;
  std::string type_name_;
};

/// SAX handler: builds the DOM through nlohmann's own DOM builder while bounding depth and value
/// count (without recursion or callbacks, which are quadratic) and remembering which light and field
/// the parser is in, so that a number overflow ("1e999") can be reported against its field.
class BoundedSax {
 public:
  explicit BoundedSax(json& result) : dom_(result, false) {}
  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return value() && dom_.number_float(v, s); }
  bool string(json::string_t& v) { return value() && dom_.string(v); }
  bool binary(json::binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) { return value() && enter(false) && dom_.start_object(n); }
  bool start_array(std::size_t n) { return value() && enter(true) && dom_.start_array(n); }
  bool end_object() { leave(); return dom_.end_object(); }
  bool end_array() { leave(); return dom_.end_array(); }
  bool key(json::string_t& k) {
    // Keys of one object: counted and capped, duplicates found by hash (linear overall).
    Level& level = levels_[size_t(depth_)];
    if (++level.count > kMaxKeysPerObject) {
      error_ = where() + "more than " + std::to_string(kMaxKeysPerObject) + " fields in one object";
      return false;
    }
    if (!level.keys.insert(k).second) {
      error_ = where() + "field '" + printableText(k) + "': appears twice (duplicate keys are ambiguous)";
      return false;
    }
    if (depth_ == 1) top_key_ = k;
    if (depth_ == 3 && top_key_ == "lights") field_ = k;
    return dom_.key(k);
  }
  template <class Exception>
  bool parse_error(std::size_t byte, const std::string& token, const Exception& ex) {
    std::string what = ex.what();
    const size_t p = what.find("] ");
    if (p != std::string::npos) what = what.substr(p + 2);
    if (ex.id == 406 && light_ >= 0 && !field_.empty())
      error_ = "light " + std::to_string(light_) + ": field '" + printableText(field_) + "': must be finite (got " +
               printableText(token) + ", out of range for a double)";
    else
      error_ = "not valid JSON: at byte " + std::to_string(byte) + ": " + printableText(what);
    return false;
  }
  const std::string& error() const { return error_; }

 private:
  bool value() {
    if (++values_ > kMaxJsonValues) {
      error_ = "not a lights file: more than " + std::to_string(kMaxJsonValues) + " JSON values";
      return false;
    }
    if (depth_ == 2 && top_key_ == "lights") {
      // Lights are counted as they are parsed: the limit stops the parse, not the DOM afterwards.
      if (++light_ >= long(kMaxLights)) {
        error_ = "too many lights: more than " + std::to_string(kMaxLights);
        return false;
      }
      field_.clear();
    }
    if (depth_ >= 1 && levels_[size_t(depth_)].array && !(depth_ == 2 && top_key_ == "lights") &&
        ++levels_[size_t(depth_)].count > kMaxArrayElements) {
      error_ = where() + "more than " + std::to_string(kMaxArrayElements) + " elements in one array";
      return false;
    }
    return true;
  }
  bool enter(bool array) {
    if (++depth_ > kMaxJsonDepth) {
      error_ = "not a lights file: nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels";
      return false;
    }
    Level& level = levels_[size_t(depth_)];
    level.array = array;
    level.count = 0;
    level.keys.clear();
    return true;
  }
  void leave() { --depth_; }
  /// "light N: " inside a light, else "".
  std::string where() const {
    return depth_ >= 3 && top_key_ == "lights" && light_ >= 0 ? "light " + std::to_string(light_) + ": " : "";
  }

  struct Level {
    bool array = false;
    size_t count = 0;                     ///< keys of an object, elements of an array
    std::unordered_set<std::string> keys;  ///< an object's keys so far
  };
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  size_t values_ = 0;
  int depth_ = 0;
  long light_ = -1;
  std::string top_key_, field_, error_;
  std::array<Level, kMaxJsonDepth + 1> levels_;
};

void parseOrThrow(std::string_view text, const std::string& name, LightList* out) {
  // A NUL byte would end the parse silently with the rest of the file ignored.
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw Invalid{name + ": not a lights file: NUL byte at byte " + std::to_string(nul)};
  json doc;
  BoundedSax sax(doc);
  if (!json::sax_parse(text.begin(), text.end(), &sax) || doc.is_discarded())
    throw Invalid{name + ": " + (sax.error().empty() ? "not valid JSON" : sax.error())};
  if (!doc.is_object()) throw Invalid{name + ": top level must be an object with a \"lights\" array (got " + kindOf(doc) + ")"};
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "lights") throw Invalid{name + ": unknown top-level field '" + printableText(it.key()) + "' (only \"lights\" is allowed)"};
  auto lights = doc.find("lights");
  if (lights == doc.end()) throw Invalid{name + ": missing field 'lights' (expected an array of lights)"};
  if (!lights->is_array()) throw Invalid{name + ": field 'lights' must be an array (got " + kindOf(*lights) + ")"};
  if (lights->size() > kMaxLights)
    throw Invalid{name + ": too many lights: " + std::to_string(lights->size()) + " (at most " + std::to_string(kMaxLights) + ")"};
  LightList list;
  list.lights.reserve(lights->size());
  for (size_t i = 0; i < lights->size(); ++i) {
    const json& l = (*lights)[i];
    if (!l.is_object()) throw Invalid{name + ": light " + std::to_string(i) + ": must be an object (got " + kindOf(l) + ")"};
    list.lights.push_back(LightReader(name, i, l).read());
  }
  *out = std::move(list);
}

}  // namespace

bool normaliseSpotDirection(const glm::dvec3& d, glm::dvec3* out) {
  const double m = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  if (!(m > 0.0)) return false;
  const glm::dvec3 s = d / m;  // scaled first so tiny or huge vectors normalise without under/overflow
  const double len2 = glm::dot(d, d);
  // An already-unit direction is kept bit for bit, so that writing and reading round-trips.
  *out = std::isfinite(len2) && std::fabs(len2 - 1.0) <= 1e-14 ? d : s / std::sqrt(glm::dot(s, s));
  return true;
}

bool parseLightsJson(std::string_view text, const std::string& name, LightList* out, std::string* err) {
  try {
    parseOrThrow(text, name, out);
    return true;
  } catch (const Invalid& e) {
    if (err) *err = e.message;
  } catch (const std::bad_alloc&) {
    if (err) *err = name + ": out of memory";
  } catch (const std::exception& e) {
    if (err) *err = name + ": " + e.what();
  }
  return false;
}

bool readLightsJson(const std::string& path, LightList* out, std::string* err) {
  std::string text;
  if (!readFileBytes(path, kMaxLightsFileBytes, &text, err)) return false;
  return parseLightsJson(text, path, out, err);
}

std::string lightsToJson(const LightList& list) {
  using ojson = nlohmann::ordered_json;
  auto v3 = [](const glm::dvec3& v) { return ojson::array({v.x, v.y, v.z}); };
  // One light per line: diff-friendly, and compact enough for kMaxLights lights.
  std::string text = "{\"lights\": [";
  bool first = true;
  for (const Light& L : list.lights) {
    ojson o = ojson::object();
    switch (L.type) {
      case LightType::Point: o["type"] = lightTypeName(L.type); o["position"] = v3(L.position); break;
      case LightType::Spot:
        o["type"] = lightTypeName(L.type);
        o["position"] = v3(L.position);
        o["direction"] = v3(L.direction);
        o["inner_angle_deg"] = L.inner_angle_deg;
        o["outer_angle_deg"] = L.outer_angle_deg;
        break;
      case LightType::Line: o["type"] = lightTypeName(L.type); o["start"] = v3(L.position); o["end"] = v3(L.end); break;
    }
    o["color"] = v3(L.color);
    o["intensity"] = L.intensity;
    o["radius"] = L.radius;
    o["diffuse_only"] = L.diffuse_only;
    ojson planes = ojson::array();
    for (int p = 0; p < std::clamp(L.num_clip_planes, 0, kMaxClipPlanes); ++p) {
      const glm::dvec4& c = L.clip_planes[p];
      planes.push_back(ojson::array({c.x, c.y, c.z, c.w}));
    }
    o["clip_planes"] = std::move(planes);
    o["stencil_mask"] = int(L.stencil_mask);
    text += (first ? "\n  " : ",\n  ") + o.dump();
    first = false;
  }
  return text + (first ? "]}\n" : "\n]}\n");
}

bool writeLightsJson(const std::string& path, const LightList& lights, std::string* err) {
  const std::string text = lightsToJson(lights);
  LightList check;
  std::string why;
  if (!parseLightsJson(text, "lights", &check, &why)) {  // never write a file the reader would refuse
    if (err) *err = path + ": refusing to write invalid lights (" + why + ")";
    return false;
  }
  return writeBytesAtomically(path, text, err);
}

}  // namespace tileshade
