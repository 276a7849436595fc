// cli/commands.h — the tileshade subcommands (one file each) and what they share.
#pragma once
#include <string>
#include <vector>

#include "command_line/arguments.h"
#include "scene/default_scene.h"

namespace tileshade::cli {

using Argv = std::vector<std::string>;
// The parser's names, as every command (and every cli/ header) uses them.
using command_line::Arguments;
using command_line::CommandSpec;
using command_line::handleParse;
using command_line::helpText;
using command_line::OptionSpec;

int runRender(const Argv& argv);
int runExportScene(const Argv& argv);
int runImportScene(const Argv& argv);
int runCompare(const Argv& argv);
int runReport(const Argv& argv);
int runBench(const Argv& argv);
int runErrorReport(const Argv& argv);
int runMathAccuracy(const Argv& argv);
int runScan(const Argv& argv);
int runBuild(const Argv& argv);
int runKeygen(const Argv& argv);
int runBuildOne(const Argv& argv);      ///< hidden: the per-edge step ninja runs
int runBuildCatalog(const Argv& argv);  ///< hidden: the final catalog step
int runProbeBlob(const Argv& argv);     ///< hidden: the child `watch` probes a fresh blob in
int runCompileServer(const Argv& argv); ///< hidden: the child of `--compile-path server`
int runWatch(const Argv& argv);

/// Options every scene-consuming command shares (--scene / --gbuffer / --lights, and the
/// default scene's --width/--height/--num-lights/--seed).
std::vector<OptionSpec> sceneOptions();
/// Loads the scene those options name. *label describes it for messages ("default 1280x720").
bool loadScene(const Arguments& args, Scene* scene, std::string* label, std::string* err);

/// Prints "tileshade <command>: <message>" to stderr and returns exit status 1.
int fail(const std::string& command, const std::string& message);

}  // namespace tileshade::cli
