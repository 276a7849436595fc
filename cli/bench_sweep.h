// cli/bench_sweep.h — the overlay-size sweep of `tileshade bench`: its budget steps (default
// down to übershader-only) and its chart (frame ms and hit rate against overlay KiB, PNG).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "overlay_runtime/catalog.h"

namespace tileshade::cli {

/// Blob sizes of one (ISA, mode) in a catalog.
struct SweepBudget {
  size_t uber_bytes = 0;    ///< the übershader's code size
  size_t largest_blob = 0;  ///< the largest other blob's code size
  size_t blobs = 0;         ///< blobs of this ISA and mode, übershader included
  double mean_blob = 0;     ///< mean code size of the others
};
SweepBudget sweepBudget(const Catalog& catalog, KernelIsa isa, PermutationKey mode);

struct SweepStep {
  std::string label;  ///< "64 KiB", "uber + 1 blob", "uber only"
  size_t bytes = 0;   ///< overlay_bytes (a multiple of 64)
};
/// The steps below the default overlay area (default_bytes), largest first: 64, 48, 32, 24 and
/// 16 KiB, room for the übershader plus the largest blob, the übershader alone (quick: 32 KiB
/// and übershader-only). Steps above the default or below the übershader are left out.
std::vector<SweepStep> sweepSteps(const SweepBudget& b, size_t default_bytes, bool quick);

struct SweepPoint {
  double overlay_kib = 0, frame_ms = 0, hit_percent = 0, exact_percent = 0;
};
/// Writes the sweep chart as SVG: perm frame ms (with the uber frame ms as a flat reference line) on the
/// left axis, hit rate and exact-permutation share in percent on the right.
bool writeSweepPlot(const std::string& path, const std::string& title, const std::vector<SweepPoint>& points,
                    double uber_ms, std::string* err);

}  // namespace tileshade::cli
