// include/tileshade/catalog.h — the permutation kernels a Renderer may load: blobs embedded in the
// executable (tileshade_add_permutations(KEYS ...) builds them from a key list) or a directory
// written by `tileshade build --keys FILE`.
//
// Ownership and threads: a Catalog is a cheap, copyable handle to an immutable set of validated
// blobs (shared ownership). Copies may be used from any thread at once; a Renderer keeps its own
// reference, so a Catalog may be destroyed while renderers still use its blobs.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tileshade {
class Catalog;  // the runtime's (overlay_runtime/catalog.h)
}

namespace tileshade::api {

enum class Specular : uint8_t { Exact, SphericalGaussian };

/// What a catalog directory must prove before its blobs can run (docs/overlay_runtime.md, "Trust").
struct DirectoryTrust {
  bool trust_permissions = false;     ///< accept files and directories others can write (native code!)
  std::string require_signature_key;  ///< non-empty: a public key file (tileshade keygen); catalog.sig must verify
};

class Catalog {
 public:
  /// An empty catalog: no blobs (a Renderer in Permutations mode refuses it).
  Catalog();
  ~Catalog();
  Catalog(const Catalog&);
  Catalog& operator=(const Catalog&);

  /// The blobs tileshade_add_permutations() linked into this executable (the übershaders of both
  /// specular modes at least), each validated like a file.
  static Catalog embedded();
  /// The blobs of a `tileshade build --out` directory, checked against its catalog.json (digests,
  /// owners and modes, optionally its signature). False with *error when the directory cannot be
  /// trusted; single bad blobs are refused (see refusals()) and the rest kept.
  static bool fromDirectory(const std::string& dir, const DirectoryTrust& trust, Catalog* out, std::string* error);
  /// Validated blobs (one per key and ISA).
  size_t blobCount() const;
  /// The permutation key bits (docs/formats.md, "Permutation keys") of every blob for `isa`
  /// ("avx2", "avx512"), the übershaders' included, in catalog order; empty for an unknown ISA.
  std::vector<uint32_t> keyBits(const std::string& isa) const;
  /// One line per refused blob: "<file>: <reason>".
  std::vector<std::string> refusals() const;
  /// The refusals in one line (counts by kind and the first few files), for a warning; "" if none.
  std::string refusalSummary() const;
  /// This catalog plus the übershaders of `specular` linked into this executable (those of
  /// embedded()), for every ISA whose own übershader the catalog lacks (e.g. refused): a frame then
  /// never lacks one. *added_isas (optional) receives the names of the ISAs added ("avx2", ...).
  Catalog withExecutableUbershaders(Specular specular, std::vector<std::string>* added_isas) const;

  struct Impl;  ///< defined inside the library

 private:
  friend class Renderer;
  // The in-tree door between a handle and the runtime's catalog (api/catalog_impl.h, not installed).
  friend Catalog publicCatalog(std::shared_ptr<const tileshade::Catalog> catalog);
  friend std::shared_ptr<const tileshade::Catalog> runtimeCatalog(const Catalog& catalog);
  explicit Catalog(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace tileshade::api
