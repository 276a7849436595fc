// scene_import/model.cpp — loadModel: picks the OBJ or glTF loader by extension, then validates.
#include "scene_import/model.h"

#include <algorithm>
#include <filesystem>

#include "scene_import/gltf_loader.h"
#include "scene_import/model_validation.h"
#include "scene_import/obj_loader.h"

namespace tileshade::import {

bool loadModel(const std::string& path, Model* out, std::string* err) {
  *out = Model{};
  out->path = path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *err = path + ": not a readable file";
    return false;
  }
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  bool ok = false;
  if (ext == ".obj") ok = loadObj(path, out, err);
  else if (ext == ".gltf" || ext == ".glb") ok = loadGltf(path, out, err);
  else {
    *err = path + ": unknown model format '" + ext + "' (expected .obj, .gltf or .glb)";
    return false;
  }
  if (!ok) return false;
  if (out->materials.empty()) {
    ModelMaterial m;
    m.name = "(default)";
    out->materials.push_back(m);
  }
  return validateModel(out, err);
}

}  // namespace tileshade::import
