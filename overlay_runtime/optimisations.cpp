// overlay_runtime/optimisations.cpp — tileshade/optimisations.def expanded into the runtime's table and switches.
#include "overlay_runtime/optimisations.h"

#include "master_shader/kernel_abi.h"

namespace tileshade {
namespace {

constexpr OptimisationInfo kTable[] = {
#define TS_OPTIMISATION(Enumerator, Bit, Flag, KernelBit, HostSwitch, SameBits, On, Off) \
  {1u << (Bit), Flag, uint32_t(KernelBit), HostSwitch, (SameBits) != 0, On, Off},
#include "tileshade/optimisations.def"
};

constexpr uint32_t kernelBitsOfTable() {
  uint32_t bits = 0;
  for (const OptimisationInfo& r : kTable) bits |= r.kernel_bit;
  return bits;
}
constexpr bool oneSwitchEach() {
  for (const OptimisationInfo& r : kTable)
    if ((r.kernel_bit != 0) == (r.host_switch != nullptr)) return false;
  return true;
}
constexpr bool bitsDistinct() {
  uint32_t seen = 0, kernel_seen = 0;
  for (const OptimisationInfo& r : kTable) {
    if ((seen & r.bit) || (kernel_seen & r.kernel_bit)) return false;
    seen |= r.bit;
    kernel_seen |= r.kernel_bit;
    for (const OptimisationInfo& q : kTable)
      if (&q != &r && r.host_switch && q.host_switch == r.host_switch) return false;
  }
  return true;
}
static_assert(kernelBitsOfTable() == TS_OPT_ALL, "every TS_OPT_* switch needs one row in tileshade/optimisations.def");
static_assert(oneSwitchEach(), "each row of tileshade/optimisations.def has a kernel bit or a host switch, not both");
static_assert(bitsDistinct(), "two rows of tileshade/optimisations.def share a bit, a kernel bit or a host switch");

}  // namespace

std::span<const OptimisationInfo> optimisations() { return kTable; }

const OptimisationInfo* findOptimisation(const std::string& flag) {
  for (const OptimisationInfo& r : kTable)
    if (flag == r.flag) return &r;
  return nullptr;
}

std::string optimisationFlagList() {
  std::string s;
  for (const OptimisationInfo& r : kTable) s += (s.empty() ? "" : ", ") + std::string(r.flag);
  return s;
}

void disableOptimisations(uint32_t disabled, RenderOptions* o) {
  for (const OptimisationInfo& r : kTable) {
    if (!(disabled & r.bit)) continue;
    o->kernel_options &= ~r.kernel_bit;
    if (r.host_switch) o->*r.host_switch = false;
  }
}

std::vector<std::string> disabledOptimisationFlags(const RenderOptions& o) {
  std::vector<std::string> flags;
  for (const OptimisationInfo& r : kTable)
    if ((r.kernel_bit && !(o.kernel_options & r.kernel_bit)) || (r.host_switch && !(o.*r.host_switch)))
      flags.push_back(r.flag);
  return flags;
}

}  // namespace tileshade
