// cli/bench_divider_floor.h — what a light-quad's divisions alone cost on this core: the floor
// under the bench's per-shaded-light-quad rows.
#pragma once

#include "permutations/kernel_isa.h"

namespace tileshade::cli {

/// Best nanoseconds per light-quad of the shipping kernel's three divider operations on 16 lanes
/// (1 / (bias + d2), then sqrt(d2) and 1 / that), for eight independent light-quads at a time, in
/// the instructions of `isa` (AVX-512: one 16-lane operation each; AVX2: two 8-lane ones).
double dividerFloorNsPerLightQuad(KernelIsa isa);

}  // namespace tileshade::cli
