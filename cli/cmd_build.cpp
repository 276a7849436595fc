// cli/cmd_build.cpp — `tileshade build`, the hidden per-edge steps `build-one` and
// `build-catalog`, and the hidden children `probe-blob` and `compile-server`: thin wrappers over the ts_build_tool library (build_tools/build_command.h).
#include "build_tools/blob_probe.h"
#include "build_tools/build_command.h"
#include "build_tools/compile_server.h"
#include "cli/commands.h"

namespace tileshade::cli {

int runBuild(const Argv& argv) { return build::runBuildCommand(argv, "tileshade"); }
int runBuildOne(const Argv& argv) { return build::runBuildOneCommand(argv, "tileshade"); }
int runBuildCatalog(const Argv& argv) { return build::runBuildCatalogCommand(argv, "tileshade"); }
int runProbeBlob(const Argv& argv) { return build::runProbeBlobCommand(argv, "tileshade"); }
int runCompileServer(const Argv& argv) { return build::runCompileServerCommand(argv, "tileshade"); }

}  // namespace tileshade::cli
