// build_tools/inprocess_compiler.h — the in-process compile path: loads the compiler module
// (clang's and lld's libraries, build_tools/inprocess/) on first use, checks that it is this
// machine's compiler, and runs a preprocess, compile or link command line inside the process.
#pragma once
#include <string>
#include <vector>

#include "build_tools/toolchain.h"

namespace tileshade::build {

/// How a blob is compiled: `driver` spawns clang-19 twice and ld.lld-19 once per blob (and is
/// the only path a --launcher can wrap); `inprocess` runs the same command lines through the
/// libraries; `server` runs them through the same libraries in a persistent child process per
/// builder thread (build_tools/compile_server.h: a compiler crash or hang kills only the child);
/// `auto` is inprocess when the module loads, else driver.
enum class CompilePath : uint8_t { Auto, Driver, InProcess, Server };
const char* compilePathName(CompilePath p);
bool parseCompilePath(const std::string& name, CompilePath* out);

/// Where the module is looked for: <executable dir>/../lib/tileshade/, then the build tree.
std::vector<std::string> inprocessModuleCandidates();
/// The first candidate that exists; empty when none does.
std::string inprocessModulePath();

/// The identity of the in-process compiler for the cache address, without loading it: the
/// module file that would be loaded (lld is linked into it) and the libclang-cpp and libLLVM it
/// links, each by path, size and modification time. False when no module file exists.
bool inprocessProducer(std::string* producer, std::string* err);

/// Loads the module (once per process; later calls return the first outcome) and checks that it
/// is this machine's compiler: the linked libclang-cpp must print the clang-19 binary's version
/// and the linked lld the ld.lld-19 binary's (their --version, memoised in cache_dir), because
/// blobs must come from the compiler that built the host's übershaders. *err says what failed.
bool loadInprocessCompiler(const Toolchain& tc, const std::string& cache_dir, std::string* err);

/// The versions the module's libraries report, e.g. "Debian clang version 19.1.7 (3~deb12u1)" and
/// "Debian LLD 19.1.7" (loads the module, without the check).
bool inprocessLibraryVersions(std::string* clang, std::string* lld, std::string* err);
/// The check of loadInprocessCompiler: the binaries' first --version lines against the libraries'.
bool sameCompilerVersions(const std::string& clang_binary_line, const std::string& lld_binary_line,
                          const std::string& lib_clang, const std::string& lib_lld, std::string* err);

/// The first line of `tool --version` (memoised in cache_dir), e.g. "Debian clang version 19.1.7 (3~deb12u1)".
bool toolVersionLine(const std::string& tool, const std::string& cache_dir, std::string* line, std::string* err);

/// The tool's command lines (argv[0] = the tool), run in the process. Diagnostics as the tool
/// prints them. loadInprocessCompiler() must have returned true.
bool inprocessPreprocess(const std::vector<std::string>& argv, std::string* text, std::string* diagnostics);
bool inprocessCompile(const std::vector<std::string>& argv, std::string* object, std::string* diagnostics);
bool inprocessLink(const std::vector<std::string>& argv, std::string* diagnostics);
/// 0 while this process's in-process compiler never crashed; else the signal it crashed with (-1:
/// a fatal error). That call failed with the crash in its diagnostics and the process went on; the
/// compiler's state is unknown since, so compiles move to the compile server (runLibraryTool, blob_compiler.cpp).
int inprocessCrashSignal();
/// How the calling thread's last inprocessPreprocess or inprocessCompile ended: 0, the signal of
/// the crash it recovered from, or -1 (a fatal error).
int inprocessLastCallCrash();

}  // namespace tileshade::build
