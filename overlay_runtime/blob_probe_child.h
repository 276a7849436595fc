// overlay_runtime/blob_probe_child.h — the child of the probe of a fresh blob (`probe-blob`, run
// by build_tools/blob_probe.h's probeBlob in its own process with a time limit): it loads the blob
// and the übershader of its mode, runs both on synthetic subtiles of exactly its key's features and
// compares every output bit; a fault prints one line naming the signal and the probe subtile.
#pragma once
#include <string>
#include <vector>

namespace tileshade {

/// `probe-blob --blob B --uber U`. Exit 0 passed, 3 differs, 4 wrote outside, 5 refused
/// (permutations/blob_probe_protocol.h); a kernel's fault kills it with that signal.
int runProbeBlobCommand(const std::vector<std::string>& argv, const std::string& program);

}  // namespace tileshade
