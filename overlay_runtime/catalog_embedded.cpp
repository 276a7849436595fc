// overlay_runtime/catalog_embedded.cpp — the blobs linked into the executable, if any.
#include "overlay_runtime/catalog.h"

#include "tileshade/embedded_blobs.h"

namespace tileshade {

// Weak: an executable that embeds blobs links a generated, strong definition.
__attribute__((weak)) std::span<const EmbeddedBlob> embeddedBlobs() { return {}; }

void Catalog::addEmbedded() {
  for (const EmbeddedBlob& b : embeddedBlobs())
    addBlob(b.data, b.size, std::string("embedded:") + (b.name ? b.name : "?"));
}

std::vector<KernelIsa> Catalog::addEmbeddedUbershaders(PermutationKey mode) {
  std::vector<KernelIsa> added;
  const PermutationKey uber = uberKey(mode);
  for (const EmbeddedBlob& b : embeddedBlobs()) {
    BlobInfo info;
    const uint8_t* code = nullptr;
    if (parseBlob(b.data, b.size, kMaxBlobCodeSize, &info, &code) != BlobError::None || info.key != uber ||
        !cpuSupports(info.isa) || find(info.key, info.isa) >= 0)
      continue;
    if (addBlob(b.data, b.size, std::string("embedded:") + (b.name ? b.name : "?"))) added.push_back(info.isa);
  }
  return added;
}

}  // namespace tileshade
