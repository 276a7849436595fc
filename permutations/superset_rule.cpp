// permutations/superset_rule.cpp — kernel cost from features.def and the exact/superset/übershader rule.
#include "permutations/superset_rule.h"

namespace tileshade {

uint32_t estimatedKernelCost(PermutationKey key) {
  uint32_t c = 0;
  for (const FeatureInfo& f : featureTable())
    if (key.has(f.feature)) c += f.weight;
  return c;
}

bool SupersetChoice::offer(int index, PermutationKey built, uint32_t cost, uint32_t code_size) {
  if (exact_) return true;
  if (built == needed_) {
    exact_ = true;
    index_ = index;
    return true;
  }
  if (!canServe(built, needed_) || cost >= uber_cost_) return false;
  if (index_ < 0 || cost < cost_ || (cost == cost_ && code_size < code_size_)) {
    index_ = index;
    cost_ = cost;
    code_size_ = code_size;
  }
  return false;
}

}  // namespace tileshade
