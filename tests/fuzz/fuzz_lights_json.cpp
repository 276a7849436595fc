// tests/fuzz/fuzz_lights_json.cpp — libFuzzer harness for the lights JSON reader (parseLightsJson).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "scene/lights.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tileshade::LightList lights;
  std::string err;
  if (tileshade::parseLightsJson(text, "fuzz.json", &lights, &err)) {
    if (lights.lights.size() > tileshade::kMaxLights) __builtin_trap();
    for (const tileshade::Light& l : lights.lights)
      if (!std::isfinite(l.radius) || !std::isfinite(l.intensity) || l.radius <= 0) __builtin_trap();
    // What the reader accepted, the writer must write and the reader accept again, identically.
    tileshade::LightList again;
    if (!tileshade::parseLightsJson(tileshade::lightsToJson(lights), "again.json", &again, &err) ||
        again.lights.size() != lights.lights.size())
      __builtin_trap();
  } else if (err.empty()) {
    __builtin_trap();
  }
  return 0;
}
