// build_tools/profile_keys.h — `build --profile SCENE`: the keys the runtime's classifier
// produces for a scene (FrameRenderer in übershader mode, FrameStats.subtiles_per_key).
#pragma once
#include <string>
#include <vector>

#include "permutations/permutation_key.h"

namespace tileshade::build {

/// One canonical key a profiled frame used, in one specular mode, and on how many subtiles.
struct ProfiledKey {
  PermutationKey mode;
  PermutationKey key;
  uint64_t subtiles = 0;
};

/// Renders `scene` ("default", or a directory holding gbuffer.exr + lights.json) once per mode
/// and collects the canonical keys of its subtiles with their counts (appended to *keys). The
/// result is memoised in cache_dir/profiles/ (when cache_dir is not empty) under a hash of the
/// scene's bytes, the modes, the feature table and this executable, so a no-op rebuild does not
/// render again.
bool profileSceneKeys(const std::string& scene, const std::vector<PermutationKey>& modes,
                      const std::string& cache_dir, std::vector<ProfiledKey>* keys, std::string* err);

}  // namespace tileshade::build
