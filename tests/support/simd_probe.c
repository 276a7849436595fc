/* tests/support/simd_probe.c — simd.h's per-ISA paths (vlookup, vany, vall, vcount) behind plain C entries,
 * compiled once per kernel ISA with that ISA's -march and the kernel's flags (the path is chosen by
 * the preprocessor, so the host test cannot reach it otherwise). Entries are named
 * ts_simd_probe_<what>_<TS_PROBE_ISA>; every vector is 16 lanes in memory. */
#include "master_shader/simd.h"

#define TS_PASTE(a, b) a##_##b
#define TS_NAME(what, isa) TS_PASTE(what, isa)
#define TS_PROBE(what) TS_NAME(ts_simd_probe_##what, TS_PROBE_ISA)
#define TS_EXPORT __attribute__((visibility("default")))

void TS_PROBE(lookup)(const float* table, const uint32_t* idx, float* out);
int TS_PROBE(any)(const int32_t* lanes);
int TS_PROBE(all)(const int32_t* lanes);
uint32_t TS_PROBE(count)(const int32_t* lanes);

TS_EXPORT void TS_PROBE(lookup)(const float* table, const uint32_t* idx, float* out) {
  vu i;
  __builtin_memcpy(&i, idx, sizeof i);
  const vf r = vlookup(table, i);
  __builtin_memcpy(out, &r, sizeof r);
}

TS_EXPORT int TS_PROBE(any)(const int32_t* lanes) {
  vi m;
  __builtin_memcpy(&m, lanes, sizeof m);
  return vany(m);
}

TS_EXPORT int TS_PROBE(all)(const int32_t* lanes) {
  vi m;
  __builtin_memcpy(&m, lanes, sizeof m);
  return vall(m);
}

TS_EXPORT uint32_t TS_PROBE(count)(const int32_t* lanes) {
  vi m;
  __builtin_memcpy(&m, lanes, sizeof m);
  return vcount(m);
}
