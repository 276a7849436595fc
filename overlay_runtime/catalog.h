// overlay_runtime/catalog.h — the permutation blobs the runtime may load: read from a directory
// written by `tileshade build` or from blobs linked into the executable, every one validated
// (SPEC section 7) before any byte of it can run.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "permutations/blob_format.h"
#include "permutations/catalog_crypto.h"
#include "permutations/superset_rule.h"

namespace tileshade {

struct CatalogEntry {
  BlobInfo info;
  std::vector<uint8_t> code;  ///< validated code bytes (copied out of the file)
  std::string source;         ///< file name or "embedded"
  uint32_t cost = 0;          ///< estimated shading cost, to choose the cheapest superset
};

struct CatalogRefusal {
  std::string source;  ///< file name or "embedded:..."
  std::string reason;  ///< the whole explanation
  std::string kind;    ///< a short category for the summary ("digest mismatch", "header checksum", ...)
};

/// What a catalog directory must prove before its blobs can run (docs/overlay_runtime.md, "Trust").
struct CatalogTrust {
  bool trust_permissions = false;  ///< --trust-catalog: accept files and directories others can write
  bool require_signature = false;  ///< --require-signature: catalog.sig must verify with `signer`
  PublicKey signer{};
};

class Catalog {
 public:
  /// Validates one blob (parseBlob, then: ISA runnable on this CPU) and adds it; a refused blob
  /// is recorded with its reason and never retried. Returns true when accepted.
  bool addBlob(const uint8_t* data, size_t size, const std::string& source);
  /// Adds the blobs of a `tileshade build --out` directory, as its catalog.json lists them. Fails
  /// (nothing added) when the directory or its index cannot be trusted: wrong owner or mode,
  /// missing or invalid catalog.json, or, with trust.require_signature, a missing or wrong
  /// signature or any blob that does not match its digest. Otherwise a blob whose file does not
  /// match its digest, its key or ISA, or its header checks, or a *.bin the index does not list,
  /// is refused (recorded, never retried) and the rest are added.
  bool addDirectory(const std::string& dir, std::string* err, const CatalogTrust& trust = {});
  /// Adds the blobs linked into this executable (include/tileshade/embedded_blobs.h), if any: trusted
  /// by construction (they are part of the executable).
  void addEmbedded();
  /// Adds the executable's own übershaders of `mode` for every ISA the catalog lacks one for;
  /// returns the ISAs added (for a warning). Used when a directory's übershaders were refused.
  std::vector<KernelIsa> addEmbeddedUbershaders(PermutationKey mode);
  /// One line for many refusals: counts by kind and the first few files.
  std::string refusalSummary(size_t examples = 3) const;

  const std::vector<CatalogEntry>& entries() const { return entries_; }
  const std::vector<CatalogRefusal>& refusals() const { return refusals_; }
  /// Index of the entry for (key, isa), or -1.
  int find(PermutationKey key, KernelIsa isa) const;
  /// The best ISA the CPU runs for which the catalog has the übershader of `mode` (-1 if none).
  bool chooseIsa(PermutationKey mode, KernelIsa* out) const;

 private:
  bool addBlobAs(const uint8_t* data, size_t size, const std::string& source, const PermutationKey* want_key,
                 const KernelIsa* want_isa);
  void refuse(const std::string& source, const std::string& kind, const std::string& detail = "");

  std::vector<CatalogEntry> entries_;
  std::vector<CatalogRefusal> refusals_;
};

}  // namespace tileshade
