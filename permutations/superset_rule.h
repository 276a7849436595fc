// permutations/superset_rule.h — the key resolution rule shared by the runtime's overlay cache and
// `build --max-keys`: the exact key, else the cheapest built superset cheaper than the übershader,
// else the übershader.
#pragma once
#include <cstdint>

#include "permutations/permutation_key.h"

namespace tileshade {

/// The estimated cost of a kernel: its enabled presence features weighted by how much per-pixel
/// work each adds (features.def's Weight column, docs/overlay_runtime.md). Used only to rank supersets.
uint32_t estimatedKernelCost(PermutationKey key);

/// The rule, fed one built kernel at a time (docs/overlay_runtime.md, "Resolution"): the first
/// offered kernel of exactly `needed` wins; otherwise the cheapest offered kernel that canServe
/// `needed` and costs less than the übershader (a superset no cheaper than it is no better and
/// would cost a load); on equal cost the smaller code, then the one offered first; none: the
/// übershader.
class SupersetChoice {
 public:
  SupersetChoice(PermutationKey needed, uint32_t uber_cost) : needed_(needed), uber_cost_(uber_cost) {}
  /// Offers built kernel `index`; returns true when it is the exact key (nothing can beat it).
  bool offer(int index, PermutationKey built, uint32_t cost, uint32_t code_size = 0);
  bool exact() const { return exact_; }
  /// The exact or the chosen superset's index; -1: the übershader.
  int index() const { return index_; }

 private:
  PermutationKey needed_;
  uint32_t uber_cost_;
  bool exact_ = false;
  int index_ = -1;
  uint32_t cost_ = 0, code_size_ = 0;
};

}  // namespace tileshade
