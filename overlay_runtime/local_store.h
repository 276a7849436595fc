// overlay_runtime/local_store.h — a worker's local-store data block, laid out by its map
// (permutations/local_store_plan.h, docs/local_store.md).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "master_shader/kernel_abi.h"
#include "permutations/contracts.h"
#include "permutations/local_store_plan.h"

namespace tileshade {

/// The data block of one worker's local store (map.data_bytes): allocated once, 64-byte aligned,
/// never resized. Its overlay area is the overlay cache's executable memory, not part of this block.
class LocalStore {
 public:
  explicit LocalStore(const LocalStoreMap& map);
  const LocalStoreMap& map() const { return map_; }
  uint8_t* base() { return mem_.get(); }
  uint32_t* gbufferPlane(int plane) {
    return reinterpret_cast<uint32_t*>(base() + map_.gbuffer) + size_t(plane) * TS_TILE_SIZE * TS_TILE_SIZE;
  }
  uint16_t* output() { return reinterpret_cast<uint16_t*>(base() + map_.output); }
  float* accum() { return reinterpret_cast<float*>(base() + map_.accum); }
  ts_UnpackTables* tables() { return reinterpret_cast<ts_UnpackTables*>(base() + map_.tables); }
  ts_FrameConstants* frame() { return reinterpret_cast<ts_FrameConstants*>(base() + map_.frame); }
  ts_Light* lights() { return reinterpret_cast<ts_Light*>(base() + map_.lights); }
  float (*planes())[4] { return reinterpret_cast<float (*)[4]>(base() + map_.planes); }
  uint16_t* list(int subtile) {
    TS_DASSERT(subtile >= 0 && subtile < int((TS_TILE_SIZE / TS_SUBTILE_W) * (TS_TILE_SIZE / TS_SUBTILE_H)));
    return reinterpret_cast<uint16_t*>(base() + map_.lists) + size_t(subtile) * map_.light_capacity;
  }

 private:
  struct Free {
    void operator()(uint8_t* p) const;
  };
  LocalStoreMap map_;
  std::unique_ptr<uint8_t, Free> mem_;
};

}  // namespace tileshade
