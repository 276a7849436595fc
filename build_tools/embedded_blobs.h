// build_tools/embedded_blobs.h — permutation blobs linked into an executable by
// tileshade_add_permutations() (build_tools/cmake/TileshadePermutations.cmake), which generates
// the definition of embeddedBlobs() for the target. The runtime loads them through
// Catalog::addEmbedded() (overlay_runtime/catalog_embedded.cpp), validating each like a file.
#pragma once
#include <cstddef>
#include <span>

namespace tileshade {

struct EmbeddedBlob {
  const unsigned char* data;  ///< the .bin bytes (header + code)
  size_t size;
  const char* name;           ///< blob stem, e.g. "k7fff.avx512"
};

/// Every blob linked into this executable (empty when none was embedded).
std::span<const EmbeddedBlob> embeddedBlobs();

}  // namespace tileshade
