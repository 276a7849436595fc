// tests/test_simd_paths.cpp — simd.h's per-ISA paths, through probes compiled with each kernel
// ISA's -march (tests/support/simd_probe.c): the table lookup (the kernel's sRGB and
// specular-power tables) returns table[idx] bit for bit, and vany / vall / vcount decide as the
// plain per-lane definition does, for every index, lane and lane pattern tried.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "permutations/kernel_isa.h"

#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc)                               \
  extern "C" void ts_simd_probe_lookup_##name(const float* table, const uint32_t* idx, float* out); \
  extern "C" int ts_simd_probe_any_##name(const int32_t* lanes);                                     \
  extern "C" int ts_simd_probe_all_##name(const int32_t* lanes);                                     \
  extern "C" uint32_t ts_simd_probe_count_##name(const int32_t* lanes);
#include "permutations/kernel_isas.def"

namespace {

struct IsaProbe {
  tileshade::KernelIsa isa;
  void (*lookup)(const float*, const uint32_t*, float*);
  int (*any)(const int32_t*);
  int (*all)(const int32_t*);
  uint32_t (*count)(const int32_t*);
};

const IsaProbe kProbes[] = {
#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc) \
  {tileshade::KernelIsa::Enum, ts_simd_probe_lookup_##name, ts_simd_probe_any_##name, ts_simd_probe_all_##name, \
   ts_simd_probe_count_##name},
#include "permutations/kernel_isas.def"
};

uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// 256 entries of distinct random bit patterns (NaN payloads, negatives and denormals included):
// an exact lookup moves bits, so any arithmetic on them, or a wrong slice, shows.
std::vector<float> randomTable(uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<float> t(256);
  for (float& f : t) {
    const uint32_t u = rng();
    std::memcpy(&f, &u, 4);
  }
  return t;
}

// The ISAs this CPU runs (the host's floor ISA always does).
std::vector<IsaProbe> runnableProbes() {
  std::vector<IsaProbe> v;
  for (const IsaProbe& p : kProbes)
    if (tileshade::cpuSupports(p.isa)) v.push_back(p);
  return v;
}

}  // namespace

TEST_CASE("the kernel's table lookup returns table[idx] bit for bit for every index in every lane on each ISA",
          "[kernel-math]") {
  const std::vector<float> table = randomTable(7);
  const std::vector<IsaProbe> probes = runnableProbes();
  REQUIRE(!probes.empty());
  for (const IsaProbe& p : probes) {
    INFO("isa " << tileshade::isaName(p.isa));
    // Every index in every lane: lane k of call c reads index (c + 17 k) mod 256.
    for (uint32_t c = 0; c < 256; ++c) {
      uint32_t idx[16];
      float out[16];
      for (uint32_t k = 0; k < 16; ++k) idx[k] = (c + 17u * k) & 255u;
      p.lookup(table.data(), idx, out);
      for (uint32_t k = 0; k < 16; ++k) {
        INFO("call " << c << " lane " << k << " index " << idx[k]);
        REQUIRE(bitsOf(out[k]) == bitsOf(table[idx[k]]));
      }
    }
    // Random index vectors: lanes that share and split the permutes' 32-entry slices.
    std::mt19937 rng(11);
    for (int c = 0; c < 2000; ++c) {
      uint32_t idx[16];
      float out[16];
      for (uint32_t& i : idx) i = rng() & 255u;
      p.lookup(table.data(), idx, out);
      for (uint32_t k = 0; k < 16; ++k) REQUIRE(bitsOf(out[k]) == bitsOf(table[idx[k]]));
    }
  }
}

TEST_CASE("vany, vall and vcount decide as their per-lane definitions on each ISA, for masks and for other lane values",
          "[kernel-math]") {
  const std::vector<IsaProbe> probes = runnableProbes();
  REQUIRE(!probes.empty());
  // Lane patterns: none, each single lane, all, all but each lane, then random ones whose set
  // lanes hold -1 (a mask) or other non-zero values (1, the sign bit alone, ...).
  std::vector<std::vector<int32_t>> patterns;
  patterns.push_back(std::vector<int32_t>(16, 0));
  patterns.push_back(std::vector<int32_t>(16, -1));
  for (int k = 0; k < 16; ++k) {
    std::vector<int32_t> one(16, 0), all_but(16, -1);
    one[size_t(k)] = -1;
    all_but[size_t(k)] = 0;
    patterns.push_back(one);
    patterns.push_back(all_but);
    std::vector<int32_t> low_bit(16, 0), sign_bit(16, 0), nearly(16, -1);
    low_bit[size_t(k)] = 1;
    sign_bit[size_t(k)] = INT32_MIN;
    nearly[size_t(k)] = -2;  // all-ones but one bit: not all-ones
    patterns.push_back(low_bit);
    patterns.push_back(sign_bit);
    patterns.push_back(nearly);
  }
  std::mt19937 rng(5);
  const int32_t values[] = {-1, 1, INT32_MIN, 0x7FFFFFFF, 0x00010000};
  for (int c = 0; c < 3000; ++c) {
    std::vector<int32_t> v(16);
    for (int32_t& x : v) x = (rng() & 1u) ? values[rng() % 5] : 0;
    patterns.push_back(v);
  }
  for (const IsaProbe& p : probes) {
    INFO("isa " << tileshade::isaName(p.isa));
    for (size_t i = 0; i < patterns.size(); ++i) {
      const std::vector<int32_t>& v = patterns[i];
      bool any = false, all = true;
      uint32_t negative = 0;  // vcount's definition: the lanes whose sign bit is set
      for (int32_t x : v) {
        any = any || x != 0;
        all = all && x == -1;
        negative += x < 0;
      }
      INFO("pattern " << i);
      REQUIRE((p.any(v.data()) != 0) == any);
      REQUIRE((p.all(v.data()) != 0) == all);
      REQUIRE(p.count(v.data()) == negative);
    }
  }
}
