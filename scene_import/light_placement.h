// scene_import/light_placement.h — --lights N: seeded lights on and near the model's surfaces, scaled to its size.
#pragma once
#include <cstdint>

#include "scene/lights.h"
#include "scene_import/model.h"

namespace tileshade::import {

/// Exactly `count` lights at area-weighted random surface points, offset along the surface
/// normal: 60% points, 25% spots aimed back at the surface, 15% lines along it; 20% diffuse-only,
/// 15% clipped to the half-space in front of their surface (the plane 0.2% of the diagonal behind it). Radius 5-15% of the bounds' diagonal.
/// The same model, count and seed always give the same lights.
LightList placeLights(const Model& model, int count, uint64_t seed);

}  // namespace tileshade::import
