// build_tools/source_scanner.h — finds the master shader's PERM_* feature macros (libclang) and checks them against permutations/features.def.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace tileshade {

/// One occurrence of an identifier starting with "PERM_" in a source file.
struct MacroUse {
  std::string macro;
  std::string file;          ///< absolute, normalised
  unsigned line = 0, column = 0;
  bool in_condition = false;  ///< inside #if/#ifdef/#ifndef/#elif (else: code, a #define body, ...)
  bool active = true;         ///< false when the preprocessor skipped the region (all PERM_* = 1)
  std::string suggestion;     ///< undeclared only: the nearest table macro, or empty
};

struct ScanResult {
  std::vector<MacroUse> uses;        ///< every PERM_* identifier in conditions and code, all branches
  std::vector<std::string> includes;  ///< project files the source includes (transitively), absolute, sorted
  std::vector<std::string> system_includes;  ///< system/compiler headers included, absolute, sorted
  std::vector<std::pair<std::string, std::string>> include_edges;  ///< includer -> included, in include order
  std::vector<MacroUse> undeclared;  ///< PERM_* not in the feature table (with a suggestion)
  std::vector<MacroUse> definitions;  ///< #define / #undef of a PERM_* in the shader (an error)
  std::vector<MacroUse> defined_tests;  ///< #ifdef/#ifndef/defined() of a PERM_*: always true (a warning)
  std::vector<std::string> unused_features;  ///< table macros (not RETIRED) never used anywhere
  std::vector<std::string> diagnostics;      ///< clang errors, "file:line:col: message"

  bool clean() const { return undeclared.empty() && definitions.empty() && diagnostics.empty(); }
};

/// The clang arguments of a scan: the kernel compile flags (TILESHADE_KERNEL_FLAGS), C,
/// -march=x86-64-v4 and every table macro defined to 1 (the widest active region; inactive
/// regions are still token-scanned).
std::vector<std::string> masterShaderScanArgs();

/// Parses `source_path` with `include_dirs` (-I) and masterShaderScanArgs() + `extra_args`, then
/// token-walks every project file of its include graph (including files an inactive #include "..."
/// names) and collects PERM_* identifiers. Returns false (with *err) only when the file cannot be
/// parsed at all; problems in the source are reported in *out.
bool scanMasterShader(const std::string& source_path, const std::vector<std::string>& include_dirs,
                      const std::vector<std::string>& extra_args, ScanResult* out, std::string* err);

/// The table macro nearest to `macro` by edit distance, or empty when none is close.
std::string nearestFeatureMacro(const std::string& macro);

}  // namespace tileshade
