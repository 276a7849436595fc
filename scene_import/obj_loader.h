// scene_import/obj_loader.h — Wavefront OBJ + MTL through tinyobjloader.
#pragma once
#include <string>

#include "scene_import/model.h"

namespace tileshade::import {

/// Loads an OBJ and its MTL materials (the file's mtllib, or "<stem>.mtl" beside it when the OBJ
/// names none). Texture names are resolved beside the MTL, then in its textures/ folder, ignoring
/// case. Fills triangles, materials, textures and the per-triangle OBJ group.
bool loadObj(const std::string& path, Model* out, std::string* err);

/// Finds `name` in `dir` or `dir/textures`, exactly or ignoring case; "" when absent.
std::string resolveTexturePath(const std::string& dir, const std::string& name);

}  // namespace tileshade::import
