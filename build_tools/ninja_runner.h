// build_tools/ninja_runner.h — runs `ninja -C <out> -k 0 -j N` and re-formats its progress: on a
// terminal one updating status line (done/total, failures, elapsed, estimate), otherwise
// plain lines; every failure is shown with the failing command's own output.
#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace tileshade::build {

struct NinjaRun {
  int exit_code = -1;
  size_t finished = 0, total = 0;
  std::vector<std::string> failed;   ///< first output of each failed edge (e.g. "k0241.avx512.bin")
  std::string error;                 ///< ninja could not be run, or reported an error of its own
  double seconds = 0;
};

/// Runs ninja in out_dir. `terminal` selects the one-line status display. Output goes to log.
NinjaRun runNinja(const std::string& ninja, const std::string& out_dir, int jobs, bool terminal, std::ostream& log);

}  // namespace tileshade::build
