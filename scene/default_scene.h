// scene/default_scene.h — the built-in procedural night courtyard (G-buffer + ~1000 lights).
#pragma once
#include <cstdint>

#include "scene/gbuffer.h"
#include "scene/lights.h"

namespace tileshade {

struct DefaultSceneParams {
  int width = 1280;
  int height = 720;
  int num_lights = 1024;
  uint64_t seed = 1;
};

struct Scene {
  GBuffer gbuffer;
  LightList lights;
};

/// Generates the scene deterministically: the same parameters always give the same bytes.
/// Uses all hardware threads; at 1280x720 it takes well under a second.
Scene makeDefaultScene(const DefaultSceneParams& params);

}  // namespace tileshade
