// scene/ambient_sky.h — the night sky's ambient radiance that both G-buffer makers (the built-in
// street and imported models) bake into GB3 as ambientSky() * (0.15 + 0.85 * sky visibility).
#pragma once
#include <glm/glm.hpp>

namespace tileshade {

/// Linear RGB of the night sky seen by an unoccluded upward-facing surface.
inline glm::dvec3 ambientSky() { return glm::dvec3(0.075, 0.095, 0.17); }

}  // namespace tileshade
