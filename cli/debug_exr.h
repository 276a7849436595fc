// cli/debug_exr.h — the multi-layer debug EXR: beauty RGBA, the recorder's debug.* layers and the
// decoded G-buffer's gbuffer.* layers (names in docs/visualisation.md).
#pragma once
#include <string>
#include <vector>

#include "overlay_runtime/frame_recording.h"
#include "scene/gbuffer.h"
#include "scene/hdr_image.h"

namespace tileshade::cli {

/// The channel names written (beauty first), in the order of docs/visualisation.md.
std::vector<std::string> debugExrChannelNames(const FrameRecorder& rec);

/// Writes R, G, B, A (HALF), debug.* (UINT or FLOAT) and gbuffer.* (FLOAT/UINT) channels,
/// ZIP-compressed, atomically.
bool writeDebugExr(const std::string& path, const HdrImage& beauty, const GBuffer& gbuffer,
                   const FrameRecorder& rec, std::string* err);

}  // namespace tileshade::cli
