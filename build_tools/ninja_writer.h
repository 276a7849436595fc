// build_tools/ninja_writer.h — <out>/build.ninja: one edge per (key, ISA) running `build-one`
// (depfile, deps = gcc, restat), and a final catalog edge over every blob record.
#pragma once
#include <string>
#include <vector>

#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"

namespace tileshade::build {

struct NinjaPlan {
  std::string tool;       ///< the executable that runs build-one / build-catalog (absolute)
  std::string source;     ///< master shader source (absolute)
  std::string include_dir;
  std::string out_dir;    ///< absolute; ninja runs in it
  std::string cache_dir;  ///< empty: no cache
  std::string launcher;   ///< e.g. "ccache", "distcc"
  bool trust_cache = false;  ///< pass --trust-cache to every build-one
  std::string catalog_name;
  unsigned long long max_size = 0;  ///< 0: the default overlay area
  std::vector<PermutationKey> keys;
  std::vector<KernelIsa> isas;
};

/// The text of build.ninja for a plan.
std::string ninjaFileText(const NinjaPlan& plan);
/// Empty, or why the plan cannot be written: a control character (newline, ...) in any path or the
/// launcher, which ninja could not escape.
std::string ninjaPlanProblem(const NinjaPlan& plan);
/// Writes <out>/build.ninja (atomically, and only when its text changed); refuses a plan with a
/// ninjaPlanProblem().
bool writeNinjaFile(const NinjaPlan& plan, std::string* err);

/// $ and space escapes of ninja paths and values.
std::string ninjaEscapePath(const std::string& s);
std::string ninjaEscapeValue(const std::string& s);

}  // namespace tileshade::build
