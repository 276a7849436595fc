// overlay_runtime/optimisations.h — the switchable optimisations of tileshade/optimisations.def as the runtime applies them.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "overlay_runtime/render_options.h"

namespace tileshade {

/// One row of tileshade/optimisations.def.
struct OptimisationInfo {
  uint32_t bit;         ///< api::Optimisation value: the bit in RendererOptions::disabled_optimisations
  const char* flag;     ///< `--disable` name; bench row "uber no <flag>", error-report row "no <flag>"
  uint32_t kernel_bit;  ///< TS_OPT_* switch, or 0 for a host-side stage
  bool RenderOptions::*host_switch;  ///< that stage's switch, or nullptr
  bool same_bits;       ///< the frame is the same bits without it
  const char* on;       ///< what it does (`--disable help`)
  const char* off;      ///< what the frame does without it (`--disable help`, the error report's description)
};

/// Every row, in the table's order.
std::span<const OptimisationInfo> optimisations();
/// The row whose flag is `flag`, or nullptr.
const OptimisationInfo* findOptimisation(const std::string& flag);
/// "sky-skip, att-skip, ...": every flag, for help texts and errors.
std::string optimisationFlagList();
/// Switch off in `o` every optimisation whose bit is in `disabled` (others are left as they are).
void disableOptimisations(uint32_t disabled, RenderOptions* o);
/// The flags of the optimisations `o` has switched off, in the table's order.
std::vector<std::string> disabledOptimisationFlags(const RenderOptions& o);

}  // namespace tileshade
