// include/tileshade/embedded_blobs.h — the contract between tileshade_add_permutations() and the
// runtime: the permutation blobs linked into an executable.
//
// tileshade_add_permutations() (cmake/TileshadePermutations.cmake) generates, for its target, the
// one definition of embeddedBlobs(); an executable without it gets an empty list. The runtime loads
// them through tileshade::api::Catalog::embedded() (or, inside the project, Catalog::addEmbedded()),
// validating each blob like a file. Nothing here needs to be called by hand.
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
