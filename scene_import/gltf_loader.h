// scene_import/gltf_loader.h — glTF 2.0 (.gltf and .glb) through tinygltf.
#pragma once
#include <string>

#include "scene_import/model.h"

namespace tileshade::import {

/// Loads the default scene's node tree (transforms applied), its triangle primitives, PBR
/// metallic-roughness materials and their images, the first perspective camera and the
/// KHR_lights_punctual point and spot lights. Every accessor read is bounds-checked.
bool loadGltf(const std::string& path, Model* out, std::string* err);

}  // namespace tileshade::import
