// overlay_runtime/overlay_cache.h — one worker's code cache in the overlay area of its local
// store: the übershader pinned, permutations loaded on demand, evicted by a chosen policy, and
// each subtile key resolved exact -> cheapest built superset -> übershader.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "overlay_runtime/catalog.h"
#include "overlay_runtime/executable_memory.h"
#include "overlay_runtime/kernel_resolver.h"

namespace tileshade {

enum class EvictionPolicy : uint8_t {
  Lru,       ///< evict the least recently used permutation until the new one fits
  FlushAll,  ///< when full, evict every unpinned permutation at once (LuaJIT's policy)
};

/// Per-worker overlay statistics (SPEC section 4; one field per row of overlay_stats.def); summed
/// per frame by the renderer.
struct OverlayStats {
#define OVERLAY_COUNTER(Name, Desc) uint64_t Name = 0;
#include "overlay_runtime/overlay_stats.def"
  uint32_t last_strict_key = 0;  ///< a key of the last strict violation (for the --strict message)
  void add(const OverlayStats& o);
};

class OverlayCache final : public KernelResolver {
 public:
  /// `overlay_bytes` is the overlay area of the worker's local store (code lives in executable
  /// memory of exactly that size, accounted to the store's budget).
  /// resident_slack: when the resolved permutation is not resident, a resident superset whose
  /// estimated cost exceeds it by at most this fraction serves instead (no load; same bits).
  /// Negative disables it.
  OverlayCache(const Catalog* catalog, KernelIsa isa, bool specular_sg, size_t overlay_bytes,
               EvictionPolicy policy, float resident_slack = -1.0f);
  /// Maps the executable memory and pins the übershader. Fails when the catalog has no
  /// übershader for (isa, mode) or it does not fit the overlay area.
  bool init(std::string* err);
  /// Whether `catalog` could serve this cache: it has the übershader of (isa, mode), and it fits.
  bool accepts(const Catalog& catalog, std::string* err) const;
  KernelChoice resolve(PermutationKey key) override;
  OverlayStats& stats() { return stats_; }
  /// Switches to another catalog between frames: forgets every resident kernel (the übershader
  /// too) and every cached resolution, then pins the new catalog's übershader. Only the caller
  /// may hold `catalog` alive; the cache keeps the raw pointer. Fails (the cache unchanged) when
  /// the new catalog has no fitting übershader for this cache's ISA and mode.
  bool rebind(const Catalog* catalog, std::string* err);

 private:
  struct Resident {
    int entry;
    uint32_t offset, size;
    uint64_t last_use;
    bool pinned;
  };
  static constexpr int kMaxResident = 256;
  static constexpr uint32_t kAlign = 64;

  bool pinUber(std::string* err);  ///< loads and pins catalog_'s übershader (fits: accepts)
  int resolveEntry(PermutationKey key, KernelResolution* kind) const;
  bool findGap(uint32_t size, uint32_t* offset) const;
  void evict(int resident_index);
  int place(int entry);  ///< loads an entry; returns its resident index or -1
  int residentSubstitute(PermutationKey key, int wanted) const;  ///< resident index or -1

  const Catalog* catalog_;
  KernelIsa isa_;
  bool specular_sg_;
  size_t capacity_;
  EvictionPolicy policy_;
  float resident_slack_;
  ExecutableMemory memory_;
  int uber_entry_ = -1;
  Resident residents_[kMaxResident];
  int resident_count_ = 0;
  uint64_t clock_ = 0;
  uint64_t used_bytes_ = 0;
  std::vector<int32_t> resolution_;    ///< key bits -> (entry << 2 | kind), -1 = not yet resolved
  std::vector<int16_t> resident_of_;   ///< catalog entry -> resident index, -1 = not loaded
  OverlayStats stats_;
};

}  // namespace tileshade
