// cli/cmd_build.cpp — `tileshade build`, the hidden per-edge steps `build-one` and
// `build-catalog`, and the hidden children `probe-blob` and `compile-server`: thin wrappers over the ts_build_tool library (build_tools/build_command.h)
// and the runtime's probe child (overlay_runtime/blob_probe_child.h).
#include "build_tools/build_command.h"
#include "build_tools/compile_server.h"
#include "cli/commands.h"
#include "overlay_runtime/blob_probe_child.h"
#include "overlay_runtime/scene_key_counts.h"

namespace tileshade::cli {

int runBuild(const Argv& argv) { return build::runBuildCommand(argv, "tileshade", countSceneKeys); }
int runBuildOne(const Argv& argv) { return build::runBuildOneCommand(argv, "tileshade"); }
int runBuildCatalog(const Argv& argv) { return build::runBuildCatalogCommand(argv, "tileshade"); }
int runProbeBlob(const Argv& argv) { return tileshade::runProbeBlobCommand(argv, "tileshade"); }
int runCompileServer(const Argv& argv) { return build::runCompileServerCommand(argv, "tileshade"); }

}  // namespace tileshade::cli
