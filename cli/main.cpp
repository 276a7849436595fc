// cli/main.cpp — the tileshade executable: dispatches to one subcommand per file.
#include <iostream>
#include <string>
#include <vector>

#include "build_tools/main_guard.h"
#include "cli/commands.h"
#include "command_line/closest_name.h"

namespace {

struct Command {
  const char* name;
  int (*run)(const tileshade::cli::Argv&);
  const char* summary;
};

const Command kCommands[] = {
    {"render", tileshade::cli::runRender, "shade a scene to an fp16 HDR EXR"},
    {"export-scene", tileshade::cli::runExportScene, "write the built-in scene as gbuffer.exr + lights.json"},
    {"import-scene", tileshade::cli::runImportScene, "ray-cast an OBJ or glTF model into gbuffer.exr + lights.json"},
    {"compare", tileshade::cli::runCompare, "error metrics between two EXR images"},
    {"report", tileshade::cli::runReport, "which subtiles changed key, kernel or cost between two recorded frames"},
    {"bench", tileshade::cli::runBench, "speed against error of every optimisation, side by side"},
    {"error-report", tileshade::cli::runErrorReport, "every approximation's time and error per scene: Pareto charts, FLIP, JSON/CSV/HTML"},
    {"math-accuracy", tileshade::cli::runMathAccuracy, "ULP error and ns per call of the kernel's exp2, log2, pow, rsqrt against double"},
    {"scan", tileshade::cli::runScan, "check the master shader's PERM_* macros against the feature table"},
    {"build", tileshade::cli::runBuild, "build verified permutation blobs (content cache; in process, compile servers or ninja; launcher)"},
    {"watch", tileshade::cli::runWatch, "render while the master shader is edited: hot reload of kernels"},
    {"keygen", tileshade::cli::runKeygen, "create an Ed25519 key pair to sign catalogs (build --sign)"},
};

void printUsage(std::ostream& o) {
  o << "usage: tileshade <command> [options]    (tileshade <command> --help for details)\n\n"
       "CPU tile-based deferred shading with specialised kernels (after BF3's SPU shading).\n\n"
       "commands:\n";
  for (const Command& c : kCommands) {
    std::string n = c.name;
    n.resize(16, ' ');
    o << "  " << n << c.summary << "\n";
  }
}

int dispatch(int argc, char** argv) {
  if (argc < 2) {
    printUsage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printUsage(std::cout);
    return 0;
  }
  const tileshade::cli::Argv rest(argv + 2, argv + argc);
  for (const Command& c : kCommands)
    if (name == c.name) return c.run(rest);
  if (name == "build-one") return tileshade::cli::runBuildOne(rest);  // hidden steps of `build`
  if (name == "build-catalog") return tileshade::cli::runBuildCatalog(rest);
  if (name == "probe-blob") return tileshade::cli::runProbeBlob(rest);
  if (name == "compile-server") return tileshade::cli::runCompileServer(rest);
  std::vector<std::string> names;
  for (const Command& c : kCommands) names.push_back(c.name);
  std::cerr << "tileshade: unknown command '" << name << "'" << tileshade::command_line::didYouMean(name, names) << "\n";
  printUsage(std::cerr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  return tileshade::runGuardedMain("tileshade", [&] { return dispatch(argc, argv); });
}
