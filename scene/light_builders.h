// scene/light_builders.h — a point, spot or line light from its few defining values (the default
// scene, the error report's hard cases and the tests build their lights with these).
#pragma once
#include "scene/lights.h"

namespace tileshade {

Light makePointLight(const glm::dvec3& position, const glm::dvec3& color, double intensity, double radius);
/// `direction` is normalised; the angles are the half-angles in degrees.
Light makeSpotLight(const glm::dvec3& position, const glm::dvec3& direction, double inner_deg, double outer_deg,
                    const glm::dvec3& color, double intensity, double radius);
Light makeLineLight(const glm::dvec3& start, const glm::dvec3& end, const glm::dvec3& color, double intensity,
                    double radius);

}  // namespace tileshade
