// build_tools/blob_probe.h — the probe of a freshly built blob: it runs, in a CHILD process with a
// time limit, against the übershader on synthetic subtiles of exactly its key's features, so a
// kernel that crashes (SIGSEGV, SIGILL), hangs, writes outside its output or differs by one bit
// is refused with a reason and never runs in the renderer. This is the parent's side (the verdict
// on the child's exit); the child is overlay_runtime/blob_probe_child.h.
#pragma once
#include <string>
#include <vector>

#include "permutations/blob_probe_protocol.h"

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

/// Runs `command... probe-blob --blob B --uber U` (command: the executable, and e.g. nothing
/// else; both tileshade and tileshade-build answer probe-blob) and judges its exit
/// (permutations/blob_probe_protocol.h).
ProbeVerdict probeBlob(const std::vector<std::string>& command, const std::string& blob_file,
                       const std::string& uber_file, double time_limit_seconds);

}  // namespace tileshade::build
