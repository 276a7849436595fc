// overlay_runtime/uber_kernels.cpp — the host-linked übershaders, one pair (exact, sg) per row of
// permutations/kernel_isas.def (compiled by master_shader/CMakeLists.txt from the same table).
#include "overlay_runtime/kernel_resolver.h"

extern "C" {
#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc) \
  void ts_uber_exact_##name(const ts_SubtileJob*);                  \
  void ts_uber_sg_##name(const ts_SubtileJob*);                     \
  void ts_uber_static_##name(const ts_SubtileJob*);                 \
  void ts_uber_exact_rsqrt3_##name(const ts_SubtileJob*);           \
  void ts_uber_exact_rsqrt2_##name(const ts_SubtileJob*);           \
  void ts_uber_exact_rsqrt1_##name(const ts_SubtileJob*);           \
  void ts_uber_exact_fastexplog_##name(const ts_SubtileJob*);       \
  void ts_uber_exact_prevexplog_##name(const ts_SubtileJob*);
#include "permutations/kernel_isas.def"
}

namespace tileshade {

// The math-tier variants are master_shader/CMakeLists.txt's TILESHADE_MATH_VARIANTS.
ts_KernelEntry uberKernel(KernelIsa isa, bool specular_sg, KernelMath math) {
  if (specular_sg && math != KernelMath::Shipping) return nullptr;
  switch (isa) {
#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc)  \
  case KernelIsa::Enum:                                                \
    switch (math) {                                                    \
      case KernelMath::Shipping: return specular_sg ? ts_uber_sg_##name : ts_uber_exact_##name; \
      case KernelMath::Rsqrt3: return ts_uber_exact_rsqrt3_##name;     \
      case KernelMath::Rsqrt2: return ts_uber_exact_rsqrt2_##name;     \
      case KernelMath::Rsqrt1: return ts_uber_exact_rsqrt1_##name;     \
      case KernelMath::FastExpLog: return ts_uber_exact_fastexplog_##name; \
      case KernelMath::PrevExpLog: return ts_uber_exact_prevexplog_##name; \
    }                                                                  \
    return nullptr;
#include "permutations/kernel_isas.def"
  }
  return nullptr;  // not a row of the table: the caller's isa came from a validated source
}

ts_KernelEntry staticUberKernel(KernelIsa isa) {
  switch (isa) {
#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc) \
  case KernelIsa::Enum: return ts_uber_static_##name;
#include "permutations/kernel_isas.def"
  }
  return nullptr;
}

UberResolver::UberResolver(KernelIsa isa, bool specular_sg, bool static_uber, KernelMath math)
    : entry_(static_uber ? staticUberKernel(isa) : uberKernel(isa, specular_sg, math)) {
  PermutationKey mode;
  mode.set(Feature::SpecSg, specular_sg);
  uber_bits_ = uberKey(mode).bits;
}

}  // namespace tileshade
