// permutations/kernel_isa.cpp — the ISA table expanded, and the CPU checks its rows name (cpuid + xgetbv).
#include "permutations/kernel_isa.h"

#include <cpuid.h>

#include <algorithm>

namespace tileshade {

namespace {

struct IsaRow {
  KernelIsa isa;
  const char* name;
  const char* march;
  bool (*cpu_check)();
  int preference;
  const char* description;
};

uint64_t xgetbv0() {
  uint32_t lo, hi;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (uint64_t(hi) << 32) | lo;
}

// x86-64-v3: AVX2, FMA, F16C, BMI1/2, MOVBE, LZCNT, and the OS saving YMM state.
bool cpuRunsX86_64_v3() {
  unsigned a, b, c, d;
  if (!__get_cpuid(1, &a, &b, &c, &d)) return false;
  const bool osxsave = c & (1u << 27), fma = c & (1u << 12), f16c = c & (1u << 29),
             movbe = c & (1u << 22), avx = c & (1u << 28);
  if (!(osxsave && avx && fma && f16c && movbe)) return false;
  if ((xgetbv0() & 0x6) != 0x6) return false;  // XMM and YMM state
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  const bool avx2 = b & (1u << 5), bmi1 = b & (1u << 3), bmi2 = b & (1u << 8);
  unsigned a1, b1, c1, d1;
  const bool lzcnt = __get_cpuid(0x80000001, &a1, &b1, &c1, &d1) && (c1 & (1u << 5));
  return avx2 && bmi1 && bmi2 && lzcnt;
}

// x86-64-v4: x86-64-v3 plus AVX-512 F/BW/CD/DQ/VL and the OS saving opmask and ZMM state.
bool cpuRunsX86_64_v4() {
  if (!cpuRunsX86_64_v3()) return false;
  unsigned a, b, c, d;
  if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return false;
  const bool f = b & (1u << 16), dq = b & (1u << 17), cd = b & (1u << 28), bw = b & (1u << 30),
             vl = b & (1u << 31);
  const bool zmm_state = (xgetbv0() & 0xE6) == 0xE6;  // opmask, ZMM_Hi256, Hi16_ZMM
  return f && dq && cd && bw && vl && zmm_state;
}

constexpr IsaRow kIsas[] = {
#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc) \
  {KernelIsa::Enum, #name, March, CpuCheck, Preference, Desc},
#include "permutations/kernel_isas.def"
};

const IsaRow* row(KernelIsa isa) {
  for (const IsaRow& r : kIsas)
    if (r.isa == isa) return &r;
  return nullptr;
}

}  // namespace

const std::vector<KernelIsa>& kernelIsasByPreference() {
  static const std::vector<KernelIsa> order = [] {
    std::vector<const IsaRow*> rows;
    for (const IsaRow& r : kIsas) rows.push_back(&r);
    std::sort(rows.begin(), rows.end(), [](const IsaRow* a, const IsaRow* b) {
      return a->preference != b->preference ? a->preference > b->preference : a < b;  // ties: table order
    });
    std::vector<KernelIsa> v;
    for (const IsaRow* r : rows) v.push_back(r->isa);
    return v;
  }();
  return order;
}

bool isKnownIsaId(uint32_t id) {
  for (const IsaRow& r : kIsas)
    if (uint32_t(r.isa) == id) return true;
  return false;
}

const char* isaName(KernelIsa isa) { return row(isa) ? row(isa)->name : "unknown-isa"; }
const char* isaMarch(KernelIsa isa) { return row(isa) ? row(isa)->march : "unknown-isa"; }
const char* isaDescription(KernelIsa isa) { return row(isa) ? row(isa)->description : "unknown ISA"; }

bool parseIsa(const std::string& name, KernelIsa* out) {
  for (const IsaRow& r : kIsas)
    if (name == r.name || name == r.march) {
      *out = r.isa;
      return true;
    }
  return false;
}

std::string isaNameList() {
  std::string s;
  for (const IsaRow& r : kIsas) s += (s.empty() ? "" : ", ") + std::string(r.name);
  return s;
}

bool cpuSupports(KernelIsa isa) { return row(isa) && row(isa)->cpu_check(); }

KernelIsa bestCpuIsa() {
  for (KernelIsa isa : kernelIsasByPreference())
    if (cpuSupports(isa)) return isa;
  return kernelIsasByPreference().back();  // the host build's own floor
}

}  // namespace tileshade
