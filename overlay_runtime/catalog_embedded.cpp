// overlay_runtime/catalog_embedded.cpp — the blobs linked into the executable, if any.
#include "overlay_runtime/catalog.h"

#include "build_tools/embedded_blobs.h"

namespace tileshade {

// Weak: an executable that embeds blobs links a generated, strong definition.
__attribute__((weak)) std::span<const EmbeddedBlob> embeddedBlobs() { return {}; }

void Catalog::addEmbedded() {
  for (const EmbeddedBlob& b : embeddedBlobs())
    addBlob(b.data, b.size, std::string("embedded:") + (b.name ? b.name : "?"));
}

}  // namespace tileshade
