// cli/bench_key_sets.h — `tileshade bench --key-sets`: several catalogs (e.g. `build --max-keys N`
// for several N) measured side by side, interleaved frame by frame with the übershader: keys per
// frame, blobs built, kernels the frame's keys resolve to, steady-state hit rate at the default
// overlay budget, and frame time (median and quartiles).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "overlay_runtime/catalog.h"
#include "scene/default_scene.h"

namespace tileshade::cli {

struct KeySetRow {
  std::string label;                       ///< "embedded" or the directory
  std::shared_ptr<const Catalog> catalog;
};

/// "embedded" or a `tileshade build --out DIR` directory per comma-separated item, loaded with
/// the trust rules of --permutations (trust_permissions: --trust-catalog).
bool loadKeySetRows(const std::string& list, bool trust_permissions, std::vector<KeySetRow>* rows, std::string* err);

/// Measures uber and every row interleaved (`frames` rounds after a cold frame) and prints the table.
/// isa: the kernels' ISA for every row (nullptr: the best this CPU runs).
bool runKeySetBench(const Scene& scene, const std::vector<KeySetRow>& rows, long long frames, const KernelIsa* isa,
                    std::string* err);

}  // namespace tileshade::cli
