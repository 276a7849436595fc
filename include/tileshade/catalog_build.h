// include/tileshade/catalog_build.h — building a catalog at run time from a key list (CMake
// component tileshade::build; an application that only renders links tileshade::runtime alone).
//
// The blobs are compiled by the same steps as `tileshade build` (clang-19, ld.lld-19 and
// llvm-objcopy-19 must be installed), one (key, ISA) at a time through the content cache, verified,
// indexed in <out_dir>/catalog.json, and loaded back as a Catalog through every check
// Catalog::fromDirectory() makes. An out_dir may be reused: blobs already built there for this
// source are kept as they are, and the outputs of keys an earlier build had but this one does not
// (<keyId>.<isa>.bin/.h/.o/.json/.d) are removed, so the catalog holds exactly this key list; no
// other file is touched. Threads: buildCatalog() may be called from any thread; two calls must not
// share an out_dir.
#pragma once
#include <string>
#include <vector>

#include "tileshade/catalog.h"
#include "tileshade/renderer.h"

namespace tileshade::api {

struct CatalogBuildOptions {
  std::string out_dir;              ///< required: where <key>.<isa>.bin/.h/.o and catalog.json go (created)
  /// Kernel ISAs by name ("avx2", "avx512"; "best": the best this CPU runs); empty: every ISA of the
  /// kernel table.
  std::vector<std::string> isas;
  /// The directory holding master_shader/ (an installed package: find_package(tileshade) sets
  /// tileshade_SHADER_ROOT). Empty: the source tree this library was built from.
  std::string shader_root;
  std::string cache_dir;            ///< content cache; empty: <out_dir>/.cache
  bool use_cache = true;            ///< false: compile every blob
  int jobs = 0;                     ///< parallel compiles; 0: one per hardware thread
  bool progress = false;            ///< print `tileshade build`'s progress line on stderr
  std::string catalog_name = "permutations";
};

struct CatalogBuildReport {
  size_t blobs = 0;       ///< blobs built (keys, übershaders included, x ISAs)
  size_t from_cache = 0;  ///< of them, taken from the content cache when they were built
  size_t stale_removed = 0;  ///< blobs of an earlier build in out_dir that this key list lacks, removed
  double seconds = 0;
};

/// Builds every key of `keys` (written like `tileshade build --keys` lines: feature names joined
/// by '|', numbers, ids k0241, or uber / uber-exact / uber-sg; canonicalised and de-duplicated),
/// plus the übershaders of both specular modes, for every ISA of options.isas, and returns the
/// validated catalog in *out. False with *error (naming the key and the reason, with clang's
/// first diagnostics) when a key does not parse, a tool is missing or a blob fails; *out is then
/// unchanged.
bool buildCatalog(const std::vector<std::string>& keys, const CatalogBuildOptions& options, Catalog* out,
                  CatalogBuildReport* report, std::string* error);

}  // namespace tileshade::api
