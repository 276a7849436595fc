// cli/public_scene.h — a loaded scene (cli/commands.h loadScene) as the public API's G-buffer view
// and light list, which `render` and `watch` hand to tileshade::api::Renderer like any client.
#pragma once
#include <vector>

#include "scene/default_scene.h"
#include "tileshade/frame_views.h"
#include "tileshade/light.h"

namespace tileshade::cli {

/// A view of the scene's G-buffer planes (no copy; valid while the scene is unchanged).
api::GBufferView publicView(const GBuffer& gbuffer);
/// Every light as the public type (an exact copy of every field).
std::vector<api::Light> publicLights(const LightList& lights);

}  // namespace tileshade::cli
