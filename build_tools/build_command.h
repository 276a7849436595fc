// build_tools/build_command.h — the entry points of the permutation build commands, shared by
// `tileshade build|build-one` (cli/cmd_build.cpp) and the standalone `tileshade-build`.
#pragma once
#include <string>
#include <vector>

#include "build_tools/profile_keys.h"

namespace tileshade::build {

/// `build`: selects keys, writes <out>/build.ninja, runs ninja, writes catalog.json and the
/// report. `program` names the executable in messages ("tileshade", "tileshade-build");
/// count_keys renders a --profile scene (the runtime's countSceneKeys, overlay_runtime/scene_key_counts.h).
int runBuildCommand(const std::vector<std::string>& argv, const std::string& program,
                    const SceneKeyCounter& count_keys);
/// `build-one` (build_one.h) and `build-catalog` (catalog_writer.h), the steps ninja runs.
int runBuildOneCommand(const std::vector<std::string>& argv, const std::string& program);
int runBuildCatalogCommand(const std::vector<std::string>& argv, const std::string& program);

}  // namespace tileshade::build
