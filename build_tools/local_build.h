// build_tools/local_build.h — the in-process build of `tileshade build --compile-path inprocess`:
// every (key, ISA) through buildOne on a pool of -j threads in this process (no ninja, no process
// per blob), outputs already of their blob kept as they are, with the ninja path's progress lines.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "build_tools/build_one.h"

namespace tileshade::build {

struct LocalBuildRun {
  size_t finished = 0, total = 0;
  std::vector<std::string> failed;  ///< stems that failed (their error and diagnostics went to the log)
  std::string first_error;          ///< the first failure's error and the start of its diagnostics
  double seconds = 0;
};

/// Builds every request (each with keep_current set) on `jobs` threads, the biggest keys first.
/// `terminal` selects the one updating status line.
LocalBuildRun runLocalBuild(std::vector<BlobCompileRequest> requests, const std::string& cache_dir, int jobs,
                            bool terminal, std::ostream& log);

}  // namespace tileshade::build
