// overlay_runtime/scene_key_counts.h — the keys the classifier produces for a scene: one frame in
// übershader mode, its subtiles per key (FrameStats.subtiles_per_key). `build --profile` is handed
// this function by the executable (build_tools/profile_keys.h, SceneKeyCounter).
#pragma once
#include <cstdint>
#include <map>
#include <string>

#include "permutations/permutation_key.h"
#include "scene/default_scene.h"

namespace tileshade {

/// Renders `scene` once with RenderOptions{} (übershader mode, default culling and local store) in
/// the specular mode of `mode` and adds its subtile count per key bits to *subtiles_per_key.
bool countSceneKeys(const Scene& scene, PermutationKey mode, std::map<uint32_t, uint64_t>* subtiles_per_key,
                    std::string* err);

}  // namespace tileshade
