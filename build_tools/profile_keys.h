// build_tools/profile_keys.h — `build --profile SCENE`: the keys the runtime's classifier
// produces for a scene, counted by a function the executable hands in (the runtime's
// countSceneKeys, overlay_runtime/scene_key_counts.h: build_tools does not include the runtime).
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "permutations/permutation_key.h"
#include "scene/default_scene.h"

namespace tileshade::build {

/// One canonical key a profiled frame used, in one specular mode, and on how many subtiles.
struct ProfiledKey {
  PermutationKey mode;
  PermutationKey key;
  uint64_t subtiles = 0;
};

/// Renders `scene` once in the übershader mode of `mode` and adds its subtiles per canonical key
/// bits to *subtiles_per_key; false with *err when it cannot.
using SceneKeyCounter = std::function<bool(const Scene& scene, PermutationKey mode,
                                           std::map<uint32_t, uint64_t>* subtiles_per_key, std::string* err)>;

/// Renders `scene` ("default", or a directory holding gbuffer.exr + lights.json) once per mode
/// (through count_keys) and collects the canonical keys of its subtiles with their counts (appended
/// to *keys). The
/// result is memoised in cache_dir/profiles/ (when cache_dir is not empty) under a hash of the
/// scene's bytes, the modes, the feature table and this executable, so a no-op rebuild does not
/// render again.
bool profileSceneKeys(const std::string& scene, const std::vector<PermutationKey>& modes,
                      const std::string& cache_dir, const SceneKeyCounter& count_keys,
                      std::vector<ProfiledKey>* keys, std::string* err);

}  // namespace tileshade::build
