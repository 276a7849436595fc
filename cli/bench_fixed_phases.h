// cli/bench_fixed_phases.h — `tileshade bench --fixed-phases`: the worker's phases (DMA, scan,
// culling, shading) with each fixed-phase switch on and off, interleaved frame by frame.
#pragma once
#include <memory>
#include <string>

#include "overlay_runtime/catalog.h"
#include "scene/default_scene.h"

namespace tileshade::cli {

/// Prints the table; catalog may be null (then no perm row). False only when a frame fails.
/// isa: the kernels' ISA for every row (nullptr: the best this CPU runs).
bool runFixedPhaseBench(const Scene& scene, std::shared_ptr<const Catalog> catalog, long long frames,
                        const KernelIsa* isa, std::string* err);

}  // namespace tileshade::cli
