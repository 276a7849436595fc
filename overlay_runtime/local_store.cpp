// overlay_runtime/local_store.cpp — local store layout and allocation.
#include "overlay_runtime/local_store.h"

#include <cstdlib>
#include <cstring>
#include <new>

namespace tileshade {

static size_t align64(size_t x) { return (x + 63) & ~size_t(63); }

bool planLocalStore(size_t total_bytes, size_t overlay_bytes, uint32_t light_capacity,
                    LocalStoreMap* out, std::string* err) {
  if (light_capacity < 16) light_capacity = 16;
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
  m.overlay = at;
  if (at >= total_bytes) {
    *err = "local store of " + std::to_string(total_bytes) + " bytes cannot hold its fixed regions (" +
           std::to_string(at) + " bytes with a tile light capacity of " + std::to_string(light_capacity) + ")";
    return false;
  }
  const size_t rest = total_bytes - at;
  if (overlay_bytes == 0) overlay_bytes = rest;
  if (overlay_bytes > rest) {
    *err = "overlay area of " + std::to_string(overlay_bytes) + " bytes does not fit: the local store of " +
           std::to_string(total_bytes) + " bytes has " + std::to_string(rest) + " left after its fixed regions";
    return false;
  }
  m.overlay_bytes = overlay_bytes;
  *out = m;
  return true;
}

void LocalStore::Free::operator()(uint8_t* p) const { std::free(p); }

LocalStore::LocalStore(const LocalStoreMap& map) : map_(map) {
  void* p = std::aligned_alloc(64, align64(map.total));
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, align64(map.total));
  mem_.reset(static_cast<uint8_t*>(p));
}

}  // namespace tileshade
