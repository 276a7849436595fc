// cli/debug_exr.h — the multi-layer debug EXR: beauty RGBA, the recorder's debug.* layers and the
// decoded G-buffer's gbuffer.* layers (names in docs/visualisation.md).
#pragma once
#include <string>
#include <vector>

#include "tileshade/frame_recording.h"
#include "scene/atomic_file.h"
#include "scene/gbuffer.h"
#include "scene/hdr_image.h"

namespace tileshade::cli {

/// A FileWriter (scene/atomic_file.h) of R, G, B, A (HALF), debug.* (UINT or FLOAT) and gbuffer.*
/// (FLOAT/UINT) channels, ZIP-compressed. The arguments must outlive the writer.
FileWriter debugExrWriter(const HdrImage& beauty, const GBuffer& gbuffer, const api::FrameRecording& rec);
/// debugExrWriter() through an exclusive temporary renamed on success.
bool writeDebugExr(const std::string& path, const HdrImage& beauty, const GBuffer& gbuffer,
                   const api::FrameRecording& rec, std::string* err);

}  // namespace tileshade::cli
