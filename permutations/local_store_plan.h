// permutations/local_store_plan.h — a worker's local-store budget and its map (docs/local_store.md):
// a fact shared by the runtime (which allocates it) and the build tool (no blob may exceed the
// default overlay area).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace tileshade {

constexpr size_t kDefaultLocalStoreBytes = 256 * 1024;
/// Lights one tile pass can hold; a tile touching more is shaded in several passes (no light is
/// ever dropped, and the summation order is unchanged, so the result is identical).
constexpr uint32_t kDefaultTileLightCapacity = 512;

/// How one budget of `total` bytes is spent. The data regions lie in one block, at these byte
/// offsets (all 64-byte aligned, in address order); the overlay area is code, so it is not in that
/// block but a separate executable mapping of exactly overlay_bytes (overlay_runtime/
/// executable_memory.h), made only when permutations are loaded.
struct LocalStoreMap {
  size_t total = 0;          ///< the budget: data_bytes + overlay_bytes + any part left unused
  size_t gbuffer = 0;        ///< 5 planes of 64x64 words: the tile's G-buffer ("DMA in")
  size_t output = 0;         ///< 64x64 fp16 RGBA: the shaded tile ("DMA out")
  size_t accum = 0;          ///< 3 x 512 floats: a subtile's running sum between light passes
  size_t tables = 0;         ///< ts_UnpackTables
  size_t frame = 0;          ///< ts_FrameConstants
  size_t lights = 0;         ///< ts_Light[light_capacity], the tile pass's lights grouped by type
  size_t planes = 0;         ///< float[4][plane_capacity], their clip planes
  size_t lists = 0;          ///< uint16[8][light_capacity], each subtile's indices
  size_t data_bytes = 0;     ///< the data block's size (the end of `lists`, aligned)
  size_t overlay_bytes = 0;  ///< the overlay (code) area
  uint32_t light_capacity = 0;
  uint32_t plane_capacity = 0;
};

/// Lays out a budget of `total_bytes`. When overlay_bytes is 0 the overlay area takes what the data
/// regions leave; otherwise exactly overlay_bytes (the remainder is neither allocated nor used).
/// Fails when the data regions with a light capacity of at least 16 leave no room.
bool planLocalStore(size_t total_bytes, size_t overlay_bytes, uint32_t light_capacity,
                    LocalStoreMap* out, std::string* err);

/// The overlay area of the default budget (kDefaultLocalStoreBytes, kDefaultTileLightCapacity):
/// no blob image may be larger.
uint64_t defaultOverlayBytes();

}  // namespace tileshade
