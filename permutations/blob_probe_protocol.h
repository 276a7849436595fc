// permutations/blob_probe_protocol.h — what the probe of a fresh blob and its judge agree on: the
// child (`probe-blob`, overlay_runtime/blob_probe_child.h) runs this many probe subtiles and
// answers with these exit statuses; the parent (build_tools/blob_probe.h) reads them.
#pragma once

namespace tileshade {

/// Probe subtiles per blob (variants of makeSyntheticSubtile).
constexpr unsigned kProbeSubtiles = 4;

/// probe-blob's exit statuses besides 0 (identical), 1 (the probe could not run), 2 (usage) and a
/// signal's 128 + N.
constexpr int kProbeExitDiffers = 3, kProbeExitWroteOutside = 4, kProbeExitRefused = 5;

}  // namespace tileshade
