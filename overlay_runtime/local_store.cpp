// overlay_runtime/local_store.cpp — allocating a local store's data block.
#include "overlay_runtime/local_store.h"

#include <cstdlib>
#include <cstring>
#include <new>

namespace tileshade {

static size_t align64(size_t x) { return (x + 63) & ~size_t(63); }

void LocalStore::Free::operator()(uint8_t* p) const { std::free(p); }

LocalStore::LocalStore(const LocalStoreMap& map) : map_(map) {
  void* p = std::aligned_alloc(64, align64(map.data_bytes));
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, align64(map.data_bytes));
  mem_.reset(static_cast<uint8_t*>(p));
}

}  // namespace tileshade
