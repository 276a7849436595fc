// scene/light_builders.cpp — point, spot and line lights from their defining values.
#include "scene/light_builders.h"

namespace tileshade {

Light makePointLight(const glm::dvec3& position, const glm::dvec3& color, double intensity, double radius) {
  Light l;
  l.type = LightType::Point;
  l.position = position;
  l.color = color;
  l.intensity = intensity;
  l.radius = radius;
  return l;
}

Light makeSpotLight(const glm::dvec3& position, const glm::dvec3& direction, double inner_deg, double outer_deg,
                    const glm::dvec3& color, double intensity, double radius) {
  Light l = makePointLight(position, color, intensity, radius);
  l.type = LightType::Spot;
  l.direction = glm::normalize(direction);
  l.inner_angle_deg = inner_deg;
  l.outer_angle_deg = outer_deg;
  return l;
}

Light makeLineLight(const glm::dvec3& start, const glm::dvec3& end, const glm::dvec3& color, double intensity,
                    double radius) {
  Light l = makePointLight(start, color, intensity, radius);
  l.type = LightType::Line;
  l.end = end;
  return l;
}

}  // namespace tileshade
