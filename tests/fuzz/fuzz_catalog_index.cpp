// tests/fuzz/fuzz_catalog_index.cpp — libFuzzer harness for the catalog index reader (parseCatalogIndex).
#include <cstdint>
#include <set>
#include <string>

#include "permutations/catalog_index.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tileshade::CatalogIndex index;
  std::string err;
  if (tileshade::parseCatalogIndex(text, "catalog.json", &index, &err)) {
    // Accepted entries: within the count limit, each file name bound to its key and ISA, no repeats.
    if (index.blobs.size() > tileshade::kMaxCatalogBlobs) __builtin_trap();
    std::set<std::string> files;
    for (const tileshade::CatalogIndexEntry& e : index.blobs)
      if (e.file != tileshade::catalogBlobFile(e.key, e.isa) || !files.insert(e.file).second) __builtin_trap();
  } else if (err.empty()) {
    __builtin_trap();
  }
  return 0;
}
