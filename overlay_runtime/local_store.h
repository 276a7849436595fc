// overlay_runtime/local_store.h — a worker's fixed-size local store and its map (docs/local_store.md).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "master_shader/kernel_abi.h"
#include "permutations/contracts.h"

namespace tileshade {

constexpr size_t kDefaultLocalStoreBytes = 256 * 1024;
/// Lights one tile pass can hold; a tile touching more is shaded in several passes (no light is
/// ever dropped, and the summation order is unchanged, so the result is identical).
constexpr uint32_t kDefaultTileLightCapacity = 512;

/// Byte offsets of each region, all 64-byte aligned, in address order.
struct LocalStoreMap {
  size_t total = 0;
  size_t gbuffer = 0;        ///< 5 planes of 64x64 words: the tile's G-buffer ("DMA in")
  size_t output = 0;         ///< 64x64 fp16 RGBA: the shaded tile ("DMA out")
  size_t accum = 0;          ///< 3 x 512 floats: a subtile's running sum between light passes
  size_t tables = 0;         ///< ts_UnpackTables
  size_t frame = 0;          ///< ts_FrameConstants
  size_t lights = 0;         ///< ts_Light[light_capacity], the tile pass's lights grouped by type
  size_t planes = 0;         ///< float[4][plane_capacity], their clip planes
  size_t lists = 0;          ///< uint16[8][light_capacity], each subtile's indices
  size_t overlay = 0;        ///< the rest: code (the overlay area)
  size_t overlay_bytes = 0;
  uint32_t light_capacity = 0;
  uint32_t plane_capacity = 0;
};

/// Lays out a store of `total_bytes`. When overlay_bytes is 0 the overlay area takes the rest;
/// otherwise exactly overlay_bytes (the remainder is unused). Fails when the fixed regions plus
/// a minimum light capacity of 16 do not fit.
bool planLocalStore(size_t total_bytes, size_t overlay_bytes, uint32_t light_capacity,
                    LocalStoreMap* out, std::string* err);

/// The memory of one worker's local store: allocated once, 64-byte aligned, never resized.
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
  uint8_t* overlay() { return base() + map_.overlay; }

 private:
  struct Free {
    void operator()(uint8_t* p) const;
  };
  LocalStoreMap map_;
  std::unique_ptr<uint8_t, Free> mem_;
};

}  // namespace tileshade
