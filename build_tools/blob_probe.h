// build_tools/blob_probe.h — the probe of a freshly built blob: it runs, in a CHILD process with a
// time limit, against the übershader on synthetic subtiles of exactly its key's features, so a
// kernel that crashes (SIGSEGV, SIGILL), hangs, writes outside its output or differs by one bit
// is refused with a reason and never runs in the renderer.
#pragma once
#include <string>
#include <vector>

namespace tileshade::build {

enum class ProbeOutcome : uint8_t {
  Passed,        ///< bit-identical to the übershader on every probe subtile
  Differs,       ///< some output bit differs from the übershader's
  WroteOutside,  ///< a byte around the output, accumulator or counters changed
  Crashed,       ///< the child died of a signal (SIGSEGV, SIGILL, SIGBUS, ...)
  TimedOut,      ///< still running at the time limit (killed)
  Refused,       ///< the blob or the übershader blob failed validation (parseBlob, ISA, key)
  Failed,        ///< the probe itself could not run (no executable, fork failed)
};
const char* probeOutcomeName(ProbeOutcome o);

struct ProbeVerdict {
  ProbeOutcome outcome = ProbeOutcome::Failed;
  std::string reason;  ///< one sentence: which subtile and pixel differ, which signal, ...
  double seconds = 0;
  bool passed() const { return outcome == ProbeOutcome::Passed; }
};

/// Probe subtiles per blob (variants of makeSyntheticSubtile).
constexpr unsigned kProbeSubtiles = 4;

/// Runs `command... probe-blob --blob B --uber U` (command: the executable, and e.g. nothing
/// else; both tileshade and tileshade-build answer probe-blob) and judges its exit.
ProbeVerdict probeBlob(const std::vector<std::string>& command, const std::string& blob_file,
                       const std::string& uber_file, double time_limit_seconds);

/// The child: `probe-blob --blob B --uber U`. Exit 0 passed, 3 differs, 4 wrote outside, 5 refused.
int runProbeBlobCommand(const std::vector<std::string>& argv, const std::string& program);

}  // namespace tileshade::build
