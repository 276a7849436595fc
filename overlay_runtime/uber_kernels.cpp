// overlay_runtime/uber_kernels.cpp — the host-linked übershaders (master_shader/CMakeLists.txt).
#include "overlay_runtime/kernel_resolver.h"

extern "C" {
void ts_uber_exact_avx2(const ts_SubtileJob*);
void ts_uber_sg_avx2(const ts_SubtileJob*);
void ts_uber_exact_avx512(const ts_SubtileJob*);
void ts_uber_sg_avx512(const ts_SubtileJob*);
}

namespace tileshade {

ts_KernelEntry uberKernel(KernelIsa isa, bool specular_sg) {
  if (isa == KernelIsa::Avx512) return specular_sg ? ts_uber_sg_avx512 : ts_uber_exact_avx512;
  return specular_sg ? ts_uber_sg_avx2 : ts_uber_exact_avx2;
}

UberResolver::UberResolver(KernelIsa isa, bool specular_sg) : entry_(uberKernel(isa, specular_sg)) {
  PermutationKey mode;
  mode.set(Feature::SpecSg, specular_sg);
  uber_bits_ = uberKey(mode).bits;
}

}  // namespace tileshade
