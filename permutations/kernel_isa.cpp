// permutations/kernel_isa.cpp — CPU feature detection for kernel dispatch.
#include "permutations/kernel_isa.h"

#include <cpuid.h>

namespace tileshade {

const char* isaName(KernelIsa isa) { return isa == KernelIsa::Avx512 ? "avx512" : "avx2"; }
const char* isaMarch(KernelIsa isa) { return isa == KernelIsa::Avx512 ? "x86-64-v4" : "x86-64-v3"; }

bool parseIsa(const std::string& name, KernelIsa* out) {
  if (name == "avx2" || name == "x86-64-v3") *out = KernelIsa::Avx2;
  else if (name == "avx512" || name == "x86-64-v4") *out = KernelIsa::Avx512;
  else return false;
  return true;
}

static uint64_t xgetbv0() {
  uint32_t lo, hi;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (uint64_t(hi) << 32) | lo;
}

bool cpuSupports(KernelIsa isa) {
  unsigned a, b, c, d;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
  const bool osxsave = c & (1u << 27), fma = c & (1u << 12), f16c = c & (1u << 29),
             movbe = c & (1u << 22), avx = c & (1u << 28);
  if (!(osxsave && avx && fma && f16c && movbe)) return false;
  const uint64_t xcr0 = xgetbv0();
  if ((xcr0 & 0x6) != 0x6) return false;  // XMM and YMM state
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  const bool avx2 = b & (1u << 5), bmi1 = b & (1u << 3), bmi2 = b & (1u << 8);
  unsigned a1, b1, c1, d1;
  const bool lzcnt = __get_cpuid(0x80000001, &a1, &b1, &c1, &d1) && (c1 & (1u << 5));
  if (!(avx2 && bmi1 && bmi2 && lzcnt)) return false;
  if (isa == KernelIsa::Avx2) return true;
  const bool f = b & (1u << 16), dq = b & (1u << 17), cd = b & (1u << 28), bw = b & (1u << 30),
             vl = b & (1u << 31);
  const bool zmm_state = (xcr0 & 0xE6) == 0xE6;  // opmask, ZMM_Hi256, Hi16_ZMM
  return f && dq && cd && bw && vl && zmm_state;
}

KernelIsa bestCpuIsa() { return cpuSupports(KernelIsa::Avx512) ? KernelIsa::Avx512 : KernelIsa::Avx2; }

}  // namespace tileshade
