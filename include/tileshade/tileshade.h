// include/tileshade/tileshade.h — the whole public API of tileshade (find_package(tileshade),
// target tileshade::runtime); see docs/embedding.md.
#pragma once
#include "tileshade/catalog.h"
#include "tileshade/frame_views.h"
#include "tileshade/light.h"
#include "tileshade/renderer.h"
#include "tileshade/scene_files.h"
