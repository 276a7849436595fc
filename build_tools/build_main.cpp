// build_tools/build_main.cpp — tileshade-build: the standalone permutation build tool (`build`,
// `build-one`, `build-catalog`, `probe-blob`, `compile-server`), separate from tileshade so tileshade can embed blobs it built.
#include <iostream>
#include <string>
#include <vector>

#include "build_tools/blob_probe.h"
#include "build_tools/build_command.h"
#include "build_tools/compile_server.h"
#include "build_tools/main_guard.h"

namespace {

int dispatch(int argc, char** argv) {
  const std::string program = "tileshade-build";
  const std::string cmd = argc > 1 ? argv[1] : "";
  const std::vector<std::string> rest(argv + (argc > 1 ? 2 : 1), argv + argc);
  if (cmd == "build") return tileshade::build::runBuildCommand(rest, program);
  if (cmd == "build-one") return tileshade::build::runBuildOneCommand(rest, program);
  if (cmd == "probe-blob") return tileshade::build::runProbeBlobCommand(rest, program);
  if (cmd == "compile-server") return tileshade::build::runCompileServerCommand(rest, program);
  if (cmd == "build-catalog") return tileshade::build::runBuildCatalogCommand(rest, program);
  std::ostream& o = cmd == "--help" || cmd == "-h" ? std::cout : std::cerr;
  o << "usage: tileshade-build build [options]      (tileshade-build build --help)\n"
       "       tileshade-build build-one --key K --isa I --source S --include DIR --out DIR [options]\n"
       "Builds verified permutation blobs of the master shader (same as `tileshade build`).\n";
  if (cmd == "--help" || cmd == "-h") return 0;
  if (!cmd.empty()) std::cerr << "tileshade-build: unknown command '" << cmd << "'\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  return tileshade::runGuardedMain("tileshade-build", [&] { return dispatch(argc, argv); });
}
