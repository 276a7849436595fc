// api/light_conversion.h — public lights to the runtime's, checked like the lights JSON reader.
#pragma once
#include <span>
#include <string>

#include "scene/lights.h"
#include "tileshade/light.h"

namespace tileshade::api {

/// Converts and checks every light (ranges of docs/formats.md, finite values, a non-zero spot
/// axis and clip-plane normal). False with *error "light <i>: field '<f>': <problem>".
bool convertLights(std::span<const Light> lights, LightList* out, std::string* error);
/// The runtime's light as the public one (exact copy of every field).
Light publicLight(const tileshade::Light& light);

}  // namespace tileshade::api
