// overlay_runtime/catalog.h — the permutation blobs the runtime may load: read from a directory
// written by `tileshade build` or from blobs linked into the executable, every one validated
// (SPEC section 7) before any byte of it can run.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "permutations/blob_format.h"

namespace tileshade {

struct CatalogEntry {
  BlobInfo info;
  std::vector<uint8_t> code;  ///< validated code bytes (copied out of the file)
  std::string source;         ///< file name or "embedded"
  uint32_t cost = 0;          ///< estimated shading cost, to choose the cheapest superset
};

struct CatalogRefusal {
  std::string source;
  std::string reason;
};

class Catalog {
 public:
  /// Validates one blob (parseBlob, then: ISA runnable on this CPU) and adds it; a refused blob
  /// is recorded with its reason and never retried. Returns true when accepted.
  bool addBlob(const uint8_t* data, size_t size, const std::string& source);
  /// Adds every *.bin of a directory (a `tileshade build --out` directory). Fails only when the
  /// directory cannot be read; refused blobs are recorded, not fatal.
  bool addDirectory(const std::string& dir, std::string* err);
  /// Adds the blobs linked into this executable (build_tools/embedded_blobs.h), if any.
  void addEmbedded();

  const std::vector<CatalogEntry>& entries() const { return entries_; }
  const std::vector<CatalogRefusal>& refusals() const { return refusals_; }
  /// Index of the entry for (key, isa), or -1.
  int find(PermutationKey key, KernelIsa isa) const;
  /// The best ISA the CPU runs for which the catalog has the übershader of `mode` (-1 if none).
  bool chooseIsa(PermutationKey mode, KernelIsa* out) const;

 private:
  std::vector<CatalogEntry> entries_;
  std::vector<CatalogRefusal> refusals_;
};

/// The estimated cost of a kernel: its enabled presence features weighted by how much per-pixel
/// work each adds (docs/overlay_runtime.md). Used only to rank supersets.
uint32_t estimatedKernelCost(PermutationKey key);

}  // namespace tileshade
