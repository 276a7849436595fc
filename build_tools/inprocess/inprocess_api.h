// build_tools/inprocess/inprocess_api.h — the interface of the in-process compiler module
// (libts_inprocess_compiler.so: clang's and lld's libraries), loaded with dlopen on first use so
// that a build that compiles nothing (and `tileshade render`) never pays for loading LLVM.
#pragma once
#include <cstdint>
#include <string>

namespace tileshade::build {

/// Bumped when the table below changes; the loader refuses a module of another version.
constexpr uint32_t kInprocessApiVersion = 2;

/// Every function is thread-safe; `argv` is a whole clang (or ld.lld) command line whose argv[0]
/// is the clang-19 binary's path (the driver finds its resource directory from it), exactly as
/// it would be spawned. Diagnostics are the tool's own text (file:line:col: error: ...).
struct InprocessApi {
  uint32_t version;
  /// clang::getClangFullVersion() of the linked libclang-cpp, e.g. "Debian clang version 19.1.7 (3~deb12u1)".
  const char* (*clang_version)();
  /// lld::getLLDVersion() of the linked lld, e.g. "Debian LLD 19.1.7".
  const char* (*lld_version)();
  /// Runs `clang -E ...` (its -MD/-MF depfile included) with the preprocessed text into *text.
  bool (*preprocess)(const char* const* argv, int argc, std::string* text, std::string* diagnostics);
  /// Runs `clang -c ...` with the object file's bytes into *object (its -o is ignored).
  bool (*compile)(const char* const* argv, int argc, std::string* object, std::string* diagnostics);
  /// Runs `ld.lld ...` (argv[0] ignored); serialised internally (lld is not re-entrant).
  bool (*link)(const char* const* argv, int argc, std::string* diagnostics);
  /// 0 until preprocess or compile recovered from a compiler crash in this process (that call
  /// returned false, its diagnostics ending in "clang crashed (signal N, ...)"); then that
  /// signal, or -1 for a fatal error. The compiler's state is unknown after it: callers move on
  /// to a fresh process (the compile server) and never call preprocess or compile here again.
  int (*crash_signal)();
  /// How the calling thread's last preprocess or compile ended: 0 (no crash), the signal of the
  /// crash it recovered from, or -1 (a fatal error).
  int (*last_call_crash)();
};

/// The module's one exported symbol.
using InprocessApiEntry = const InprocessApi* (*)();
constexpr const char* kInprocessApiSymbol = "tileshade_inprocess_api";

}  // namespace tileshade::build
