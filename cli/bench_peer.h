// cli/bench_peer.h — the bench's peer row: plain float C++ tiled deferred shading, written the
// obvious way (per-tile light list, then per pixel per light), as a user would write it instead.
#pragma once
#include <cstdint>
#include <string>

#include "scene/gbuffer.h"
#include "scene/hdr_image.h"
#include "scene/lights.h"

namespace tileshade::cli {

struct PeerStats {
  double seconds = 0;             ///< the whole frame: light setup, culling, shading, fp16 store
  uint64_t lit_light_pixels = 0;  ///< (pixel, light) pairs with att > 0 after the masks
};

/// Shades the frame (exact specular, docs/shading.md) with `workers` threads over 16x16 tiles:
/// the lights prepared per frame in float, a tile's list by box and sphere tests against the
/// tile's position bounds, then each pixel decoded and every listed light added in float.
bool renderPeerTiledDeferred(const GBuffer& gbuffer, const LightList& lights, int workers, HdrImage* out,
                             PeerStats* stats, std::string* err);

}  // namespace tileshade::cli
