// permutations/local_store_plan.cpp — the local-store map of a budget.
#include "permutations/local_store_plan.h"

#include "master_shader/kernel_abi.h"

namespace tileshade {

static size_t align64(size_t x) { return (x + 63) & ~size_t(63); }

bool planLocalStore(size_t total_bytes, size_t overlay_bytes, uint32_t light_capacity,
                    LocalStoreMap* out, std::string* err) {
  if (light_capacity < 16) light_capacity = 16;
  if (light_capacity > 65535) {  // a subtile's list holds 16-bit indices into the pass's lights
    *err = "a tile light capacity of " + std::to_string(light_capacity) +
           " is more than the subtile lists' 16-bit indices address (at most 65535)";
    return false;
  }
  LocalStoreMap m;
  m.total = total_bytes;
  m.light_capacity = light_capacity;
  m.plane_capacity = light_capacity;  // one plane per light on average; more spills to a new pass
  size_t at = 0;
  auto take = [&at](size_t bytes) {
    const size_t o = at;
    at = align64(at + bytes);
    return o;
  };
  m.gbuffer = take(size_t(TS_GBUFFER_PLANES) * TS_TILE_SIZE * TS_TILE_SIZE * 4);
  m.output = take(size_t(TS_TILE_SIZE) * TS_TILE_SIZE * 4 * 2);
  m.accum = take(size_t(3) * TS_SUBTILE_PIXELS * 4);
  m.tables = take(sizeof(ts_UnpackTables));
  m.frame = take(sizeof(ts_FrameConstants));
  m.lights = take(sizeof(ts_Light) * light_capacity);
  m.planes = take(sizeof(float) * 4 * m.plane_capacity);
  m.lists = take(sizeof(uint16_t) * 8 * light_capacity);
  m.data_bytes = at;
  if (at >= total_bytes) {
    *err = "local store of " + std::to_string(total_bytes) + " bytes cannot hold its data regions (" +
           std::to_string(at) + " bytes with a tile light capacity of " + std::to_string(light_capacity) + ")";
    return false;
  }
  const size_t rest = total_bytes - at;
  if (overlay_bytes == 0) overlay_bytes = rest;
  if (overlay_bytes > rest) {
    *err = "overlay area of " + std::to_string(overlay_bytes) + " bytes does not fit: the local store of " +
           std::to_string(total_bytes) + " bytes has " + std::to_string(rest) + " left after its data regions";
    return false;
  }
  m.overlay_bytes = overlay_bytes;
  *out = m;
  return true;
}

uint64_t defaultOverlayBytes() {
  LocalStoreMap map;
  std::string err;
  if (!planLocalStore(kDefaultLocalStoreBytes, 0, kDefaultTileLightCapacity, &map, &err)) return 0;
  return map.overlay_bytes;
}

}  // namespace tileshade
