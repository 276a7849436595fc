// cli/cmd_build.cpp — `tileshade build` and the hidden per-edge steps `build-one` and
// `build-catalog`: thin wrappers over the ts_build_tool library (build_tools/build_command.h).
#include "build_tools/blob_probe.h"
#include "build_tools/build_command.h"
#include "cli/commands.h"

namespace tileshade::cli {

int runBuild(const Argv& argv) { return build::runBuildCommand(argv, "tileshade"); }
int runBuildOne(const Argv& argv) { return build::runBuildOneCommand(argv, "tileshade"); }
int runBuildCatalog(const Argv& argv) { return build::runBuildCatalogCommand(argv, "tileshade"); }
int runProbeBlob(const Argv& argv) { return build::runProbeBlobCommand(argv, "tileshade"); }

}  // namespace tileshade::cli
