// cli/flip_png.h — a FLIP error map (scene/flip.h) as a PNG image in FLIP's magma-like colours.
#pragma once
#include <string>
#include <vector>

#include "cli/png_image.h"
#include "scene/flip.h"

namespace tileshade::cli {

Rgba8Image flipMapImage(const FlipMap& map);

}  // namespace tileshade::cli
