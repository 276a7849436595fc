// tests/support/report_scene.h — the small default scene the error-report tests shade.
#pragma once

#include "scene/default_scene.h"

namespace tileshade::test {

/// The default scene at 96x64 with 96 lights (seed 3): every material and light type, in seconds.
inline Scene smallReportScene() {
  DefaultSceneParams p;
  p.width = 96;
  p.height = 64;
  p.num_lights = 96;
  p.seed = 3;
  return makeDefaultScene(p);
}

}  // namespace tileshade::test
